// golden: program=Main_OB cycles=4
// SCL program organisation as TIA Portal's external sources write it: an ORGANIZATION_BLOCK as
// the root (Initial_Call TRUE on the first run only), a UDT, a DB with its own VAR section and
// BEGIN start values, a UDT-typed DB and an instance DB called through its quoted name.
TYPE "UDT_Limits"
VERSION : 0.1
   STRUCT
      lo : Real := -1.0;
      hi : Real := 1.0;
   END_STRUCT;
END_TYPE

FUNCTION_BLOCK "FB_Count"
TITLE = Counts calls: 100% (*not a comment*) 'not a string'
{ S7_Optimized_Access := 'TRUE' }
AUTHOR : hils
FAMILY : test
NAME : count
VERSION : 0.1
   VAR_INPUT
      step { ExternalAccessible := 'False'} : Int;
   END_VAR
   VAR_OUTPUT
      n : Int;
   END_VAR
BEGIN
   #n := #n + #step;
END_FUNCTION_BLOCK

DATA_BLOCK "Count_DB" "FB_Count"
BEGIN
   n := 10;
END_DATA_BLOCK

DATA_BLOCK "Limits_DB"
{ S7_Optimized_Access := 'TRUE' }
VERSION : 0.1
NON_RETAIN
"UDT_Limits"
BEGIN
   hi := 4.5;
END_DATA_BLOCK

DATA_BLOCK "Data"
{ S7_Optimized_Access := 'FALSE' }
VERSION : 0.1
NON_RETAIN
   VAR
      first_runs : Int;
      level : Real := 2.0;
      hist : Array[1..4] of Int;
      lim : Struct
         lo : Real;
         hi : Real;
      END_STRUCT;
   END_VAR
BEGIN
   lim.hi := 3.0;
   hist[4] := 99;
END_DATA_BLOCK

ORGANIZATION_BLOCK "Main_OB"
TITLE = "Main Program Sweep (Cycle)"
{ S7_Optimized_Access := 'TRUE' }
VERSION : 0.1
   VAR_INPUT
      Initial_Call : Bool;
      Remanence : Bool;
   END_VAR
   VAR_TEMP
      k : Int;
   END_VAR
BEGIN
   REGION first run
      IF #Initial_Call THEN
         "Data".first_runs := "Data".first_runs + 1;  // once: 1
      END_IF;
   END_REGION
   #k := #k + 2;                                       // VAR_TEMP from 0 every run: 2
   "Count_DB"(step := #k);                             // 10 + 4 * 2 = 18
   "Data".hist["Count_DB".n / 6] := "Count_DB".n;      // n = 12, 14, 16 -> hist[2] (n / 6 =
                                                       // 2), last 16; n = 18 -> hist[3] = 18
   "Data".level := LIMIT(IN := "Data".level * 2.0,     // 4, 8 -> 4.5 (Limits_DB.hi) each run
                         MN := "Limits_DB".lo, MX := "Limits_DB".hi);
   Data.lim.lo := Data.lim.hi - 1.0;                   // 3.0 - 1.0 = 2
END_ORGANIZATION_BLOCK
