// golden: program=Main cycles=1
PROGRAM Main
VAR x : REAL; END_VAR
x := LIMIT(0.0, 1.0);
x := SQRT(2.0, 3.0);
END_PROGRAM
