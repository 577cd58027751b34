// golden: program=Control cycles=1
PROGRAM Control
VAR
  i, j, k : INT;
  cls : ARRAY[0..12] OF INT;
  i_after_for : INT;
  down : ARRAY[1..5] OF INT;
  i_after_down : INT;
  exit_at : INT;
  i_after_exit : INT;
  cont_sum : INT;
  w : INT := 1;
  wcount : INT;
  rcount : INT;
  r2 : INT := 10;
  nested : INT;
  x : INT := 15;
  grade : INT;
  empty_for : INT;
  fsum : DINT;
  ret_before, ret_after : BOOL;
END_VAR
(* CASE with single values, lists, ranges, a list mixing both, and ELSE *)
FOR i := 0 TO 12 DO
  CASE i OF
    0: cls[i] := 100;
    1, 3, 5: cls[i] := 1;
    6..8: cls[i] := 2;
    2, 9..10: cls[i] := 3;
  ELSE
    cls[i] := -1;
  END_CASE;
END_FOR;
i_after_for := i;      (* the control variable ends one step past the bound: 13 *)
(* FOR with a negative step: 9, 7, 5, 3, 1 *)
k := 0;
FOR i := 9 TO 1 BY -2 DO
  k := k + 1;
  down[k] := i;
END_FOR;
i_after_down := i;     (* 1 - 2 = -1 *)
(* EXIT leaves the loop at the first i with i*i > 50: 8 (7*7 = 49) *)
FOR i := 1 TO 100 DO
  IF i * i > 50 THEN
    exit_at := i;
    EXIT;
  END_IF;
END_FOR;
i_after_exit := i;     (* EXIT keeps the current value: 8 *)
(* CONTINUE skips even j: 1+3+5+7+9 = 25 *)
FOR j := 1 TO 10 DO
  IF j MOD 2 = 0 THEN CONTINUE; END_IF;
  cont_sum := cont_sum + j;
END_FOR;
(* WHILE: 1 -> 3, 9, 27, 81, 243, 729, 2187: 7 iterations *)
WHILE w < 1000 DO
  w := w * 3;
  wcount := wcount + 1;
END_WHILE;
(* REPEAT runs its body before testing *)
REPEAT
  rcount := rcount + 1;
UNTIL rcount >= 5
END_REPEAT;
REPEAT
  r2 := r2 + 1;
UNTIL TRUE
END_REPEAT;
(* EXIT leaves only the inner loop: one count per outer iteration *)
FOR i := 1 TO 3 DO
  FOR j := 1 TO 3 DO
    IF j = 2 THEN EXIT; END_IF;
    nested := nested + 1;
  END_FOR;
END_FOR;
IF x > 20 THEN
  grade := 3;
ELSIF x > 10 THEN
  grade := 2;
ELSIF x > 5 THEN
  grade := 1;
ELSE
  grade := 0;
END_IF;
FOR i := 5 TO 1 DO       (* start beyond the bound: no iteration *)
  empty_for := empty_for + 1;
END_FOR;
FOR i := 1 TO 100 DO
  fsum := fsum + i;      (* 100 * 101 / 2 = 5050 *)
END_FOR;
ret_before := TRUE;
IF x = 15 THEN
  RETURN;
END_IF;
ret_after := TRUE;       (* not reached *)
END_PROGRAM
