// golden: program=Main cycles=12 cycle_ms=10
(* Siemens S7-1500 instructions as TIA Portal sources use them (docs/scl_timers_instructions.md):
   an IEC_TIMER instance DB, a TON_TIME multi-instance, an IEC_COUNTER, NORM_X/SCALE_X analogue
   scaling, MOVE_BLK/FILL_BLK, SWAP, DEMUX, TOD/DATE. Scan k = 1..12 runs at (k - 1) * 10 ms. *)
DATA_BLOCK "IEC_Timer_0_DB"
{ S7_Optimized_Access := 'TRUE' }
VERSION : 0.1
NON_RETAIN
"IEC_TIMER"
BEGIN
END_DATA_BLOCK

PROGRAM Main
VAR
  k : INT;
  start : BOOL;
  delay : TON_TIME;
  q_db : BOOL;
  et_db : TIME;
  dh : ARRAY[1..12] OF BOOL;
  cnt : IEC_COUNTER;
  raw : INT;
  level_m : REAL;
  hist : ARRAY[0..3] OF INT;
  copy : ARRAY[0..3] OF INT;
  sw : WORD;
  sel : ARRAY[0..2] OF INT;
  tod_end : TOD;
  days : TIME;
END_VAR
k := k + 1;
start := k >= 2;  (* rising edge in scan 2, at 10 ms *)
(* TON from 10 ms, PT 50 ms: Q from scan 7 (60 ms); in scan 12 (110 ms) ET = min(100, 50) ms *)
"IEC_Timer_0_DB".TON(IN := start, PT := T#50ms, Q => q_db, ET => et_db);
(* IN TRUE in scans 2..6 (from 10 ms): Q once ET = 20 ms, scans 4..6; IN FALSE from scan 7 *)
delay(IN := start AND NOT q_db, PT := T#20ms);
dh[k] := delay.Q;
(* CU TRUE in scans 3, 6, 9, 12: four rising edges, CV 4 >= PV 4; CTU's Q is kept in QU *)
cnt.CTU(CU := k MOD 3 = 0, R := FALSE, PV := 4);
(* scan 12: raw 27648 -> NORM_X 27648 / 27648 = 1.0 -> SCALE_X 1.0 * (4.0 - 0.0) + 0.0 = 4.0 m *)
raw := k * 2304;
level_m := SCALE_X(MIN := 0.0, VALUE := NORM_X(MIN := 0, VALUE := raw, MAX := 27648), MAX := 4.0);
(* hist[k MOD 4] := k: hist = [12, 9, 10, 11]; copy = hist[1..3], then copy[3] := -1 *)
hist[k MOD 4] := k;
MOVE_BLK(IN := hist[1], COUNT := 3, OUT => copy[0]);
FILL_BLK(IN := -1, COUNT := 1, OUT => copy[3]);
(* 12 = 16#000C -> 16#0C00 = 3072 *)
sw := SWAP(INT_TO_WORD(k));
(* scan k writes sel[k MOD 4]; K = 3 (scan 11) has no output and no OUTELSE: [12, 9, 10] *)
DEMUX(K := k MOD 4, IN := k, OUT0 => sel[0], OUT1 => sel[1], OUT2 => sel[2]);
(* 23:59:59.950 + 50 ms wraps at 24 h *)
tod_end := T_ADD(TOD#23:59:59.950, et_db);
(* 2026-01-01 .. 2026-12-21: 31+28+31+30+31+30+31+31+30+31+30 + 20 = 354 days *)
days := T_DIFF(D#2026-12-21, D#2026-01-01);
END_PROGRAM
