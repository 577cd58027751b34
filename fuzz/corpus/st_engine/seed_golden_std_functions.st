// golden: program=StdFuncs cycles=1 tolerance=1e-12
(* Transcendental values are the textbook ones (e.g. ASIN(0.5) = pi/6, ATAN(1) = pi/4),
   written to 16-17 digits; compared with a 1e-12 relative tolerance. *)
PROGRAM StdFuncs
VAR
  sq, ln1, lg, ex, ep, ep2, s, c, t, asn, acs, atn : LREAL;
  sqr : REAL;
  r2 : REAL := 2.0;
  nan_r : LREAL;
  epi : INT;
  three : INT := 3;
  a : INT := 5;
  b : INT := 3;
  cc : INT := 9;
  neg : INT := -7;
  imin : INT := -32768;
  abs1, abs2 : INT;
  absr : REAL;
  mn, mx, lim : INT;
  limr : REAL;
  rv : REAL := -3.0;
  sel1, sel0, mux1, mv : INT;
  tmin : TIME;
  mx_l : LREAL;
END_VAR
sq := SQRT(2.0);          (* 1.4142135623730951 *)
sqr := SQRT(r2);          (* in 32 bits: 1.41421353816986083984375 -> 1.4142135 *)
ln1 := LN(10.0);          (* 2.302585092994046 *)
lg := LOG(1000.0);        (* 3 *)
ex := EXP(1.0);           (* e = 2.718281828459045 *)
ep := EXPT(2.0, 10);      (* 1024 *)
ep2 := 2.0 ** 0.5;        (* sqrt 2 *)
epi := three ** 4;        (* integer power: 81 *)
s := SIN(0.5);            (* 0.479425538604203 *)
c := COS(0.5);            (* 0.8775825618903728 *)
t := TAN(0.5);            (* 0.5463024898437905 *)
asn := ASIN(0.5);         (* pi/6 = 0.5235987755982989 *)
acs := ACOS(0.5);         (* pi/3 = 1.0471975511965976 *)
atn := ATAN(1.0);         (* pi/4 = 0.7853981633974483 *)
nan_r := SQRT(-1.0);      (* IEEE: NaN, no fault *)
abs1 := ABS(neg);         (* 7 *)
abs2 := ABS(imin);        (* 32768 does not fit INT: wraps to -32768 *)
absr := ABS(rv);          (* 3 *)
mn := MIN(a, b, cc);      (* 3 *)
mx := MAX(a, b, cc, 12);  (* extensible: 12 *)
lim := LIMIT(0, a * 3, 10);       (* 15 clamped to 10 *)
limr := LIMIT(-1.0, rv, 1.0);     (* -1 *)
sel1 := SEL(TRUE, a, b);          (* G = TRUE selects IN1: 3 *)
sel0 := SEL(a > 100, a, b);       (* 5 *)
mux1 := MUX(2, a, b, cc);         (* K = 2 selects IN2: 9 *)
mv := MOVE(b);
tmin := MIN(T#5s, T#2s, T#3s);
mx_l := MAX(IN1 := 1.5, IN2 := sq);   (* formal names of an extensible function *)
END_PROGRAM
