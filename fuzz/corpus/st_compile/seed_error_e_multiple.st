// golden: program=Main cycles=1
(* Checking continues after an error: every statement below reports. *)
PROGRAM Main
VAR
  flag : BOOL;
  n : INT;
  r : REAL;
END_VAR
flag := n;
n := r;
r := SQRT(n);
n := UNKNOWN_FN(1);
FOR r := 1 TO 10 DO END_FOR;
END_PROGRAM
