// golden: program=Main cycles=1
PROGRAM Main
VAR a : REAL := 5.0; b : REAL; END_VAR
b := a MOD 2.0;
END_PROGRAM
