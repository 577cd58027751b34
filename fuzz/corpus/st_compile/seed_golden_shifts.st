// golden: program=Shifts cycles=1
PROGRAM Shifts
VAR
  w : WORD := 16#8001;
  b : BYTE := 16#81;
  shl1, shr1, rol1, ror1, rol17, shl16 : WORD;
  rol_b, ror_b : BYTE;
  dw : DWORD;
  lw : LWORD;
  band, bor : WORD;
  bxor, bnot : BYTE;
  n : INT := 3;
  shln : WORD;
END_VAR
shl1 := SHL(w, 1);     (* 1000 0000 0000 0001 << 1 = 0000 0000 0000 0010 = 2 *)
shr1 := SHR(w, 1);     (* 0100 0000 0000 0000 = 16384 *)
rol1 := ROL(w, 1);     (* the top bit wraps round: 0000 0000 0000 0011 = 3 *)
ror1 := ROR(w, 1);     (* 1100 0000 0000 0000 = 49152 *)
rol17 := ROL(w, 17);   (* 17 mod 16 = 1: 3 *)
shl16 := SHL(w, 16);   (* everything shifted out: 0 *)
rol_b := ROL(b, 4);    (* 1000 0001 -> 0001 1000 = 24 *)
ror_b := ROR(b, 1);    (* 1100 0000 = 192 *)
dw := SHL(DWORD#1, 31);    (* 2^31 = 2147483648 *)
lw := ROL(LWORD#16#8000_0000_0000_0000, 1);   (* 1 *)
band := w AND WORD#16#00FF;   (* 1 *)
bor := w OR 16#0F00;          (* 16#8F01 = 36609 *)
bxor := b XOR 16#FF;          (* 16#7E = 126 *)
bnot := NOT b;                (* 16#7E = 126 *)
shln := SHL(WORD#1, n);       (* 8 *)
END_PROGRAM
