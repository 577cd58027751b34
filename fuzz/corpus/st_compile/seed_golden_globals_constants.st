// golden: program=Globals cycles=2
(* VAR_GLOBAL (visible in functions and programs), VAR_GLOBAL CONSTANT and VAR CONSTANT used in
   array bounds, initial values and repetition counts. *)
VAR_GLOBAL CONSTANT
  N : INT := 4;
  SCALE : REAL := 0.5;
END_VAR
VAR_GLOBAL
  g_count : DINT;
  g_arr : ARRAY[1..N] OF INT := [N(1)];
END_VAR

FUNCTION Bump : DINT
VAR_INPUT delta : DINT; END_VAR
g_count := g_count + delta;
Bump := g_count;
END_FUNCTION

PROGRAM Globals
VAR CONSTANT
  M : INT := N * 2;
END_VAR
VAR
  local_arr : ARRAY[0..M - 1] OF REAL;
  last : DINT;
  k : INT;
  half : REAL;
  m_copy : INT;
END_VAR
FOR k := 1 TO N DO
  g_arr[k] := g_arr[k] + k;   (* two scans: 1 + 2k *)
END_FOR;
last := Bump(10);             (* 10, 20 *)
local_arr[M - 1] := SCALE * 3.0;
half := SCALE;
m_copy := M;
END_PROGRAM
