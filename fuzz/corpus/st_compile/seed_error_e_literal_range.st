// golden: program=Main cycles=1
PROGRAM Main
VAR x : INT := 40000; END_VAR
END_PROGRAM
