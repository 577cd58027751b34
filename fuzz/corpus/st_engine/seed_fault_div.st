PROGRAM p
VAR a : DINT := 1; b : DINT; END_VAR
a := a / b;
END_PROGRAM
