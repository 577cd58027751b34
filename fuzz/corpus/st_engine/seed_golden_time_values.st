// golden: program=Times cycles=1
PROGRAM Times
VAR
  t1 : TIME := T#1m2s500ms;
  t2 : TIME := TIME#1.5s;
  t3 : TIME := t#2h;
  t4 : TIME := T#1d2h3m4s5ms;
  t5 : TIME := T#1ms500us;
  t6 : TIME := T#-250ms;
  sum, diff, scaled, halved, rscaled : TIME;
  cmp : BOOL;
  ms, ms5 : DINT;
END_VAR
sum := t1 + t2;        (* 62.5 s + 1.5 s = 64 s *)
diff := t2 - t1;       (* -61 s *)
scaled := t2 * 3;      (* 4.5 s *)
halved := t1 / 2;      (* 31.25 s *)
rscaled := t2 * 0.5;   (* 750 ms *)
cmp := t1 > t2;
ms := TIME_TO_DINT(t1);    (* 62500 *)
ms5 := TIME_TO_DINT(t5);   (* 1.5 ms truncates to 1 *)
END_PROGRAM
