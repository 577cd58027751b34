// golden: program=Data cycles=1
(* STRUCT types with member defaults and initialisers, nested structs, enumerations with
   explicit values, multi-dimensional arrays with initialiser lists and repetition,
   aggregate assignment (copies), arrays of structs. *)
TYPE
  Point : STRUCT
    x : REAL := 1.0;
    y : REAL := 2.0;
  END_STRUCT;
  Mode : (Idle, Running := 5, Fault);
  Seg : STRUCT
    a : Point;
    b : Point := (x := 10.0, y := 20.0);
    tag : INT := 7;
  END_STRUCT;
END_TYPE

PROGRAM Data
VAR
  p : Point;
  q : Point := (y := -3.5);
  s : Seg;
  m : Mode;
  m2 : Mode := Running;
  m3 : Mode;
  mi : DINT;
  grid : ARRAY[1..2, 0..2] OF INT := [1, 2, 3, 4, 5, 6];
  g12 : INT;
  g20 : INT;
  gsum : INT;
  pts : ARRAY[0..2] OF Point;
  cube : ARRAY[0..1, 0..1, 0..1] OF DINT;
  fill : ARRAY[1..5] OF INT := [2(7), 3(0)];
  r, c : INT;
  copyp : Point;
  aa : ARRAY[1..3] OF INT := [10, 20, 30];
  bb : ARRAY[1..3] OF INT;
  case_out : INT;
  is_fault : BOOL;
END_VAR
g12 := grid[1, 2];    (* row-major: row 1 is 1, 2, 3 for columns 0..2 -> 3 *)
r := 2;
g20 := grid[r, 0];    (* computed index: 4 *)
FOR r := 1 TO 2 DO
  FOR c := 0 TO 2 DO
    gsum := gsum + grid[r, c] * r;   (* (1+2+3)*1 + (4+5+6)*2 = 36 *)
  END_FOR;
END_FOR;
pts[1].x := 5.5;
pts[2] := q;          (* struct copy *)
FOR r := 0 TO 1 DO
  FOR c := 0 TO 1 DO
    cube[r, c, 1] := r * 10 + c;
  END_FOR;
END_FOR;
m3 := Mode#Fault;     (* Fault follows Running := 5: value 6 *)
mi := TO_DINT(m3);
copyp := p;
copyp.y := 9.0;       (* p is unchanged *)
bb := aa;
bb[2] := 0;           (* aa is unchanged *)
CASE m2 OF
  Idle: case_out := 1;
  Running: case_out := 2;
ELSE
  case_out := 3;
END_CASE;
s.a.x := s.b.y + 1.0;
is_fault := m3 = Fault;
END_PROGRAM
