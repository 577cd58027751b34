// golden: program=Main cycles=1
PROGRAM Main
VAR s : INT; y : INT; END_VAR
CASE s OF
  1..5: y := 1;
  4, 9: y := 2;
END_CASE;
END_PROGRAM
