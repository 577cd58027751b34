// golden: program=Main cycles=1
PROGRAM Main
VAR a : STRING := 'x'; n : INT; w : WSTRING; END_VAR
a := a + 'y';
n := a;
a := w;
END_PROGRAM
