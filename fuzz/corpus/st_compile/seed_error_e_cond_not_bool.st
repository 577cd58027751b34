// golden: program=Main cycles=1
PROGRAM Main
VAR count : INT; END_VAR
WHILE count DO
  count := count - 1;
END_WHILE;
END_PROGRAM
