// golden: program=Strings cycles=3
(* STRING / WSTRING (docs/scl_strings.md); values after scan 3, derived by hand. Sources:
   S7-1200 System Manual (03/2014, A5E02486680-AG) 8.2 "String and character". *)
TYPE "UDT_Tag"
STRUCT
  Ptag : String[16] := 'TagName';
  unit : String[4] := 'bar';
END_STRUCT;
END_TYPE

FUNCTION Quote : STRING[8]
VAR_INPUT s : STRING[6]; END_VAR
  Quote := CONCAT('$'', s, '$'');        // IN1..IN3; 'abcdef' -> '''abcdef''' (8)
END_FUNCTION

PROGRAM Strings
VAR
  tag : "UDT_Tag";
  count : INT;
  log : STRING[20];
  msg : STRING[30];
  short : STRING[5];
  pos : INT;
  longer : BOOL;
  w : WSTRING[10] := 'Δp';
  wlen : INT;
  num : REAL;
  p : UINT;
  q : STRING[10];
  esc : STRING[8] := 'a$Tb$$';
END_VAR
  count := count + 1;                               // 3
  log := CONCAT(log, 'x');                          // 'x', 'xx', 'xxx'
  msg := CONCAT(tag.Ptag, ': ', INT_TO_STRING(count));
  // INT_TO_STRING(3) = '     3' (6 positions): 'TagName' + ': ' + '     3'
  short := msg;                                     // truncated to 5: 'TagNa'
  pos := FIND(msg, ':');                            // 8
  longer := log > 'xx';                             // 'xxx' > 'xx': equal prefix, longer
  w := CONCAT(w, '!');                              // 'Δp!', 'Δp!!', 'Δp!!!'
  wlen := LEN(w);                                   // 5
  p := 1;
  STRG_VAL(IN := '  4.5 bar', FORMAT := WORD#16#0000, P := p, OUT => num);  // 4.5, P = 6
  tag.unit := REPLACE(tag.unit, 'Pa', 3, 1);        // 'bar' -> 'Pa'; then 'Pa' stays 'Pa'
  q := Quote('abcdef');                             // '''abcdef''' (8 characters)
END_PROGRAM
