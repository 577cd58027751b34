// golden: program=Counters cycles=6
(* Counters count rising edges; SR is set-dominant, RS reset-dominant. Scans n = 1..6. *)
PROGRAM Counters
VAR
  n : INT;
  up : CTU;
  down : CTD;
  ud : CTUD;
  ud2 : CTUD;
  sr1 : SR;
  rs1 : RS;
  rt : R_TRIG;
  ft : F_TRIG;
  clk : BOOL;
  sr_hist, rs_hist, rt_hist, ft_hist : ARRAY[1..6] OF BOOL;
END_VAR
n := n + 1;
(* CU TRUE in odd scans: rising edges in scans 1, 3, 5 -> CV 3, Q = 3 >= 3 *)
up(CU := n MOD 2 = 1, R := FALSE, PV := 3);
(* LD in scan 1 loads CV := 2; CD TRUE in even scans: edges in 2, 4, 6 -> 1, 0, -1; Q = CV <= 0 *)
down(CD := n MOD 2 = 0, LD := n = 1, PV := 2);
(* CU edges in scans 2 and 4, CD edge in scan 5: 1, 2, 1 *)
ud(CU := n = 2 OR n = 4, CD := n = 5, R := FALSE, LD := FALSE, PV := 2);
(* Scan 3 has a CU and a CD edge at once: no change; scan 5 CU edge: CV 1 >= PV 1 *)
ud2(CU := n = 3 OR n = 5, CD := n = 3, PV := 1);
(* S1 in scans 2, 5; R in scans 2, 3 *)
sr1(S1 := n = 2 OR n = 5, R := n = 2 OR n = 3);
rs1(S := n = 2 OR n = 5, R1 := n = 2 OR n = 3);
sr_hist[n] := sr1.Q1;   (* set wins in scan 2: F T F F T T *)
rs_hist[n] := rs1.Q1;   (* reset wins in scan 2: F F F F T T *)
clk := (n >= 2 AND n <= 3) OR n = 5;   (* F T T F T F *)
rt(CLK := clk);
ft(CLK := clk);
rt_hist[n] := rt.Q;     (* rising in 2 and 5 *)
ft_hist[n] := ft.Q;     (* falling in 4 and 6; scan 1 (FALSE from the start) is no edge *)
END_PROGRAM
