// golden: program=Main_SCL cycles=3
(* Siemens SCL source conventions: "quoted" names, #local variables, block attributes { },
   VERSION/TITLE header lines, BEGIN, REGION/END_REGION, mixed-case keywords and types,
   line comments and block comments in both styles. *)
TYPE "UDT_Axis"
VERSION : 0.1
   STRUCT
      pos : Real;
      vel : Real := 1.5;
   END_STRUCT;
END_TYPE

FUNCTION_BLOCK "FB_Ramp"
{ S7_Optimized_Access := 'TRUE' }
TITLE = Ramp limiter
VERSION : 0.1
   VAR_INPUT
      target { ExternalAccessible := 'False'} : Real;
      rate : Real;
   END_VAR
   VAR_OUTPUT
      out : Real;
   END_VAR
   VAR_TEMP
      step : Real;
   END_VAR
BEGIN
	REGION Ramp toward the target (free text: IF THEN is not code here)
	  #step := #rate;   // VAR_TEMP: fresh every call
	  IF #out < #target - #step THEN
	    #out := #out + #step;
	  ELSIF #out > #target + #step THEN
	    #out := #out - #step;
	  ELSE
	    #out := #target;
	  END_IF;
	END_REGION
END_FUNCTION_BLOCK

FUNCTION "Clamp" : Int
{ S7_Optimized_Access := 'TRUE' }
VERSION : 0.1
   VAR_INPUT
      x : Int;
   END_VAR
BEGIN
  #Clamp := LIMIT(MN := -10, IN := #x, MX := 10);
END_FUNCTION

Program "Main_SCL"
var
  "ramp" : "FB_Ramp";
  axis : "UDT_Axis";
  "Counter" : Int;
  c1 : int;
end_var
begin
  "ramp"(target := 1.0, rate := 0.25);   (* 0.25, 0.5, 0.75 *)
  #axis.pos := "ramp".out;
  /* identifiers are case-insensitive: #counter is "Counter" */
  #counter := #Counter + 1;
  c1 := "Clamp"(x := 42);                (* 10 *)
End_Program
