// golden: program=Main cycles=1
PROGRAM Main
VAR CONSTANT limit : REAL := 10.0; END_VAR
VAR t : TON; END_VAR
limit := 5.0;
t.Q := TRUE;
END_PROGRAM
