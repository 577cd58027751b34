// golden: program=Main cycles=1
PROGRAM Main
VAR a : ARRAY[1..4, 0..1] OF REAL; END_VAR
a[4, 2] := 1.0;
END_PROGRAM
