// golden: program=Main cycles=1
PROGRAM Main
VAR t : TON; q : BOOL; END_VAR
q := t(IN := TRUE, PT := T#1s);
END_PROGRAM
