// golden: program=IntWrap cycles=1
(* Integer arithmetic wraps at the declared width (two's complement); / and MOD truncate
   toward zero. Expected values in int_wrap.json are worked out below. *)
PROGRAM IntWrap
VAR
  i16 : INT := 32767;
  u8 : USINT := 250;
  s8 : SINT := -128;
  u16 : UINT := 0;
  d : DINT := 2147483647;
  l : LINT;
  lmax : LINT := 9223372036854775807;
  ud : UDINT := 0;
  ul : ULINT := 0;
  ul_gt : BOOL;
  a : INT := 7;
  b : INT := -7;
  two : INT := 2;
  mtwo : INT := -2;
  q1, q2, q3, q4 : INT;
  m1, m2, m3, m4 : INT;
  big : INT := 300;
  mulw : INT;
  x : INT := 30000;
  mid : INT;
  mid_wide : DINT;
  imin : INT := -32768;
  mone : INT := -1;
  divmin : INT;
  negmin : SINT;
  smin : SINT := -128;
  mixed : DINT;
END_VAR
i16 := i16 + 1;        (* 32767 + 1 = 32768 -> 32768 - 65536 = -32768 *)
u8 := u8 + 10;         (* 260 mod 256 = 4 *)
s8 := s8 - 1;          (* -129 + 256 = 127 *)
u16 := u16 - 1;        (* 0 - 1 -> 65535 *)
d := d + 1;            (* 2^31 -> -2147483648 *)
l := DINT_TO_LINT(d) - 1;  (* 64-bit: -2147483649, no wrap *)
lmax := lmax + 1;      (* 2^63 -> -9223372036854775808 *)
ud := ud - 1;          (* 4294967295 *)
ul := ul - 1;          (* 18446744073709551615 = 2^64 - 1 *)
ul_gt := ul > 1;       (* unsigned compare: TRUE (as signed it would be -1 > 1) *)
q1 := a / two;         (* 3 *)
q2 := b / two;         (* -3.5 truncates toward zero: -3 *)
q3 := a / mtwo;        (* -3 *)
q4 := b / mtwo;        (* 3 *)
m1 := a MOD two;       (* 1 *)
m2 := b MOD two;       (* -1: sign of the dividend *)
m3 := a MOD mtwo;      (* 1 *)
m4 := b MOD mtwo;      (* -1 *)
mulw := big * big;     (* 90000 - 65536 = 24464 *)
mid := (x + x) / 2;    (* INT: 60000 wraps to -5536 BEFORE the division: -2768 *)
mid_wide := (INT_TO_DINT(x) + x) / 2;  (* DINT: 30000 *)
divmin := imin / mone; (* 32768 wraps to -32768 *)
negmin := -smin;       (* -(-128) = 128 wraps to -128 *)
mixed := d + i16;      (* INT widens to DINT: -2147483648 + -32768 wraps to 2147450880 *)
END_PROGRAM
