// golden: program=Main cycles=1
PROGRAM Main
VAR small : INT; wide : DINT := 100000; END_VAR
small := wide;
END_PROGRAM
