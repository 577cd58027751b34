// golden: program=Main cycles=1
PROGRAM Main
VAR x : INT; END_VAR
x := 3 $ 4;
END_PROGRAM
