// golden: program=Main cycles=1
(* Siemens instructions the engine does not support, and misuse of the supported ones
   (docs/scl_timers_instructions.md); checking continues, so each statement reports. *)
PROGRAM Main
VAR
  t : IEC_TIMER;
  b : BYTE;
  x : INT;
  a : ARRAY[0..3] OF INT;
  d : ARRAY[0..3] OF DINT;
  tm : TIME;
END_VAR
b := PEEK(area := 16#84, dbNumber := 1, byteOffset := 0);
tm := T_DIFF(IN1 := tm, IN2 := tm);
t.TOX(IN := TRUE, PT := T#1s);
t(IN := TRUE, PT := T#1s);
MOVE_BLK(IN := x, COUNT := 2, OUT => a[0]);
MOVE_BLK(IN := a[0], COUNT := 2, OUT => d[0]);
x := SWAP(x);
END_PROGRAM
