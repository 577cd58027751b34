// golden: program=Fbs cycles=3
(* FB instances with formal arguments (:= and =>), nested FBs, arrays of FBs, VAR_IN_OUT,
   functions called positionally and formally, function VAR_OUTPUT, VOID functions. *)
FUNCTION_BLOCK Integrator
VAR_INPUT x : REAL; reset : BOOL; END_VAR
VAR_OUTPUT y : REAL; calls : INT; END_VAR
IF reset THEN y := 0.0; ELSE y := y + x; END_IF;
calls := calls + 1;
END_FUNCTION_BLOCK

FUNCTION_BLOCK Pair   (* b integrates a: a.y = n, b.y = n(n+1)/2 after n calls with u = 1 *)
VAR_INPUT u : REAL; END_VAR
VAR_OUTPUT pos : REAL; vel : REAL; END_VAR
VAR a, b : Integrator; END_VAR
a(x := u);
b(x := a.y);
vel := a.y;
pos := b.y;
END_FUNCTION_BLOCK

FUNCTION_BLOCK Acc
VAR_IN_OUT total : DINT; END_VAR
VAR_INPUT add : DINT := 1; END_VAR
total := total + add;
END_FUNCTION_BLOCK

FUNCTION Lerp : REAL
VAR_INPUT a, b, t : REAL; END_VAR
Lerp := a + (b - a) * t;
END_FUNCTION

FUNCTION DivMod : DINT
VAR_INPUT n, d : DINT; END_VAR
VAR_OUTPUT rem : DINT; END_VAR
DivMod := n / d;
rem := n MOD d;
END_FUNCTION

FUNCTION Twice : DINT
VAR_INPUT v : DINT; END_VAR
VAR tmp : DINT := 100; END_VAR   (* function locals start from their initial value on every call *)
tmp := tmp + v;
Twice := tmp - 100 + v;
END_FUNCTION

FUNCTION Swap : VOID
VAR_IN_OUT p, q : INT; END_VAR
VAR t : INT; END_VAR
t := p;
p := q;
q := t;
END_FUNCTION

PROGRAM Fbs
VAR
  pr : Pair;
  total : DINT := 5;
  acc : Acc;
  acc_default : Acc;
  total2 : DINT;
  l1, l2 : REAL;
  quo, rem : DINT;
  tw : DINT;
  s1 : INT := 1;
  s2 : INT := 2;
  rising : BOOL;
  not_rising : BOOL;
  trig : R_TRIG;
  cnt : ARRAY[1..2] OF Integrator;
END_VAR
pr(u := 1.0);                            (* after 3 scans: vel 3, pos 1+2+3 = 6 *)
acc(total := total, add := 10);          (* 5 + 3*10 = 35 *)
acc_default(total := total2);            (* input default 1: 3 *)
l1 := Lerp(0.0, 10.0, 0.25);             (* positional: 2.5 *)
l2 := Lerp(t := 0.5, a := 2.0, b := 4.0);  (* formal, any order: 3 *)
quo := DivMod(-17, 5, rem => rem);       (* -3, remainder -2 *)
tw := Twice(Twice(3));                   (* inner: 103-100+3 = 6; outer: 106-100+6 = 12 *)
Swap(s1, s2);                            (* three swaps: 2, 1 *)
trig(CLK := TRUE, NOT Q => not_rising);  (* Q only in scan 1; NOT => negates *)
rising := trig.Q;
cnt[1](x := 2.0);                        (* 2, 4, 6 *)
cnt[2](x := -1.0, reset := cnt[1].y > 5.0);   (* -1, -2, then reset in scan 3: 0 *)
END_PROGRAM
