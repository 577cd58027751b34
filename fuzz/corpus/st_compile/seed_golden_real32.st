// golden: program=Real32 cycles=1
(* REAL is IEEE binary32 and is computed in 32 bits; LREAL is binary64. *)
PROGRAM Real32
VAR
  r : REAL := 16777216.0;   (* 2^24: the last integer with unit spacing in binary32 *)
  l : LREAL := 16777216.0;
  a : REAL := 0.1;
  b : REAL := 0.2;
  s : REAL;
  la : LREAL := 0.1;
  lb : LREAL := 0.2;
  ls : LREAL;
  one : REAL := 1.0;
  three : REAL := 3.0;
  third : REAL;
  lthird : LREAL;
  widened : LREAL;
  x : REAL := 1.0E20;
  over : REAL;
  lx : LREAL := 1.0E20;
  lover : LREAL;
  acc : REAL;
  lacc : LREAL;
  i : INT;
  eq_r : BOOL;
  eq_l : BOOL;
END_VAR
r := r + 1.0;       (* 2^24 + 1 is a tie between 2^24 and 2^24 + 2: round to even -> 16777216 *)
l := l + 1.0;       (* exact in binary64: 16777217 *)
s := a + b;         (* 0.1f + 0.2f = 0.300000011920928955078125 = nearest float to 0.3: prints 0.3 *)
ls := la + lb;      (* the classic binary64 result 0.30000000000000004 *)
third := one / three;        (* nearest float to 1/3 = 0.3333333432674407958984375: 0.33333334 *)
lthird := 1.0 / 3.0;         (* 0.3333333333333333 *)
widened := REAL_TO_LREAL(third);  (* exact float value, shortest binary64 text 0.3333333432674408 *)
over := x * x;      (* 1e40 > FLT_MAX (3.4e38): +Infinity in 32 bits *)
lover := lx * lx;   (* 1e40 fits binary64 *)
FOR i := 1 TO 10 DO
  acc := acc + a;   (* ten float additions of 0.1f give 1 + 2^-23 = 1.00000011920928955: 1.0000001 *)
  lacc := lacc + la;  (* binary64: 0.9999999999999999 *)
END_FOR;
eq_r := s = 0.3;    (* the literal becomes REAL 0.3f: TRUE *)
eq_l := ls = 0.3;   (* FALSE *)
END_PROGRAM
