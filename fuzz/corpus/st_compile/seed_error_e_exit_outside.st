// golden: program=Main cycles=1
PROGRAM Main
VAR x : INT; END_VAR
IF x = 0 THEN
  EXIT;
END_IF;
END_PROGRAM
