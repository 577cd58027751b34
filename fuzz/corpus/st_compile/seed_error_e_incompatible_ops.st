// golden: program=Main cycles=1
PROGRAM Main
VAR i : INT; u : UINT; r : INT; END_VAR
r := i + u;
END_PROGRAM
