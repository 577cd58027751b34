// golden: program=Main cycles=1
PROGRAM Main
VAR s : STRING := 'abc'; c : CHAR; d : STRING; END_VAR
d := s[1];
END_PROGRAM
