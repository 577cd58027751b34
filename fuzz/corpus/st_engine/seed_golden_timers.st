// golden: program=Timers cycles=8 cycle_ms=10
(* Scan n (1..8) runs at PLC time (n-1)*10 ms. *)
PROGRAM Timers
VAR
  n : INT;
  on_t : TON;
  on2 : TON;
  off_t : TOF;
  p : TP;
  ton_q_at : INT := -1;
  tof_fell_at : INT := -1;
  on2_hist : ARRAY[1..8] OF BOOL;
  tp_hist : ARRAY[1..8] OF BOOL;
  tof_hist : ARRAY[1..8] OF BOOL;
END_VAR
n := n + 1;
(* TON PT=30 ms, IN always TRUE: starts at t=0 (scan 1); ET 0,10,20,30 -> Q at scan 4. *)
on_t(IN := TRUE, PT := T#30ms);
IF on_t.Q AND ton_q_at < 0 THEN ton_q_at := n; END_IF;
(* TON PT=20 ms, IN FALSE only in scan 5: Q at scan 3 (t=20), reset in 5, restarts at
   scan 6 (t=50) and reaches PT at scan 8 (t=70). *)
on2(IN := n <> 5, PT := T#20ms);
on2_hist[n] := on2.Q;
(* TOF PT=40 ms, IN TRUE in scans 1-2: falls at scan 3 (t=20), Q drops when ET reaches 40 ms
   at t=60 = scan 7. *)
off_t(IN := n <= 2, PT := T#40ms);
tof_hist[n] := off_t.Q;
IF NOT off_t.Q AND tof_fell_at < 0 THEN tof_fell_at := n; END_IF;
(* TP PT=20 ms, IN TRUE in scans 2-3 and 5-8: pulses start at t=10 (scan 2) and t=40 (scan 5)
   and last 20 ms (Q in scans 2,3 and 5,6); IN still TRUE at the end: ET holds PT. *)
p(IN := (n >= 2 AND n <= 3) OR n >= 5, PT := T#20ms);
tp_hist[n] := p.Q;
END_PROGRAM
