// golden: program=Main cycles=1
FUNCTION_BLOCK Acc
VAR_IN_OUT total : DINT; END_VAR
total := total + 1;
END_FUNCTION_BLOCK
PROGRAM Main
VAR a : Acc; END_VAR
a();
END_PROGRAM
