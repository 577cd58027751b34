// golden: program=Conv cycles=1
(* *_TO_* conversions, TRUNC, typed and based literals. REAL -> integer rounds to nearest,
   ties to even (IEC 60559); integer -> narrower integer keeps the low bits; TIME <-> integer
   counts milliseconds. *)
PROGRAM Conv
VAR
  r1, r2, r3, r4, r5 : INT;
  d : DINT := 70000;
  narrow : INT;
  w : WORD;
  b : BYTE;
  lr : LREAL;
  lr2 : LREAL;
  tm : TIME;
  t1 : DINT;
  bo : BOOL;
  bi : INT;
  tr1, tr2 : DINT;
  si : SINT := -1;
  ui : UINT;
  ul : ULINT := 16#FFFF_FFFF_FFFF_FFFF;
  ulr : LREAL;
  sat : SINT;
  lit1 : INT;
  lit2 : WORD;
  lit3 : DINT;
  lit4 : REAL;
  lit5 : BYTE;
  lit6 : LREAL;
  gen : INT;
  wr : REAL;
END_VAR
r1 := REAL_TO_INT(2.5);      (* tie -> even: 2 *)
r2 := REAL_TO_INT(3.5);      (* 4 *)
r3 := REAL_TO_INT(-2.5);     (* -2 *)
r4 := REAL_TO_INT(2.6);      (* 3 *)
r5 := LREAL_TO_INT(-7.4);    (* -7 *)
narrow := DINT_TO_INT(d);    (* 70000 - 65536 = 4464 *)
w := INT_TO_WORD(-1);        (* 16#FFFF = 65535 *)
b := WORD_TO_BYTE(16#1234);  (* low byte 16#34 = 52 *)
lr := INT_TO_LREAL(-5);
lr2 := REAL_TO_LREAL(LREAL_TO_REAL(0.1));  (* 0.1 rounded to binary32 = 0.100000001490116119384765625 *)
tm := DINT_TO_TIME(1500);    (* T#1s500ms *)
t1 := TIME_TO_DINT(T#2m3s);  (* 123000 ms *)
bo := INT_TO_BOOL(5);        (* nonzero -> TRUE *)
bi := BOOL_TO_INT(TRUE);     (* 1 *)
tr1 := TRUNC(-2.7);          (* toward zero: -2 *)
tr2 := TRUNC(2.7);           (* 2 *)
ui := SINT_TO_UINT(si);      (* bit pattern of -1 in 16 bits: 65535 *)
ulr := ULINT_TO_LREAL(ul);   (* 2^64 - 1 rounds to 2^64 = 18446744073709551616 *)
sat := REAL_TO_SINT(300.0);  (* 300 keeps its low 8 bits: 300 - 256 = 44 *)
lit1 := INT#-5;
lit2 := WORD#16#FF;          (* 255 *)
lit3 := 2#1010 + 8#17;       (* 10 + 15 = 25 *)
lit4 := 1.0E-3;
lit5 := BYTE#2#1111_0000;    (* 240 *)
lit6 := REAL#0.1;            (* a REAL literal widened to LREAL: 0.10000000149011612 *)
gen := TO_INT(3.7);          (* generic conversion, rounds: 4 *)
wr := INT_TO_REAL(narrow);   (* 4464 *)
END_PROGRAM
