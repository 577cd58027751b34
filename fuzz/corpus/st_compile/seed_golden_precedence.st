// golden: program=Prec cycles=1
(* IEC operator precedence, highest first: ( ), function calls, **, unary - and NOT,
   * / MOD, + -, < > <= >=, = <>, AND &, XOR, OR. Each result below differs under any other
   grouping. *)
PROGRAM Prec
VAR
  x : INT := 2;
  y : INT := 3;
  z : INT := 4;
  m : INT := 17;
  t : BOOL := TRUE;
  f : BOOL := FALSE;
  xr : REAL := 2.0;
  p1, p2, p3, p4, p5, p6, p7, p8 : INT;
  r1 : REAL;
  b1, b2, b3, b4, b5, b6 : BOOL;
END_VAR
p1 := x + y * z;       (* 2 + 12 = 14, not 20 *)
p2 := (x + y) * z;     (* 20 *)
p3 := -x ** 2;         (* ** binds tighter than unary minus: -(2**2) = -4 *)
p4 := x ** 3 ** 2;     (* left to right: (2**3)**2 = 64, not 2**9 = 512 *)
p5 := z - y - x;       (* (4-3)-2 = -1 *)
p6 := z / x * y;       (* (4/2)*3 = 6, not 4/6 = 0 *)
p7 := m MOD 5 * 2;     (* (17 MOD 5)*2 = 4, not 17 MOD 10 = 7 *)
p8 := 2 + 3 * 4 - 10 / 3;   (* literals fold with the same rules: 2 + 12 - 3 = 11 *)
r1 := xr ** -1;        (* a signed exponent: 0.5 *)
b1 := x < y = t;       (* (x < y) = TRUE: TRUE *)
b2 := NOT x > y;       (* NOT binds tighter: (NOT 2) > 3 = -3 > 3: FALSE *)
b3 := t OR f AND f;    (* t OR (f AND f) = TRUE; (t OR f) AND f would be FALSE *)
b4 := t XOR t OR t;    (* (t XOR t) OR t = TRUE; t XOR (t OR t) would be FALSE *)
b5 := f AND f XOR t;   (* (f AND f) XOR t = TRUE; f AND (f XOR t) would be FALSE *)
b6 := x + 1 > y & y > x;   (* (3 > 3) AND (3 > 2) = FALSE *)
END_PROGRAM
