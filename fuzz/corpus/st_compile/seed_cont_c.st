(* FB41 CONT_C - continuous PID controller, Siemens S7 "PID Control" library, re-implemented in
   IEC 61131-3 Structured Text / S7-SCL. Interface (names, types, defaults, statics) and algorithm
   as Siemens documents them; equations in docs/plc_programs.md. The native C++ twin is
   sim/control/cont_c.cc: keep statement and operation order identical (tests compare them).

   TIA Portal: External sources > Add new external file > this file > Generate blocks from source.
   The library already has a CONT_C (FB41): if it is in the project, rename this block first
   (e.g. replace "FUNCTION_BLOCK CONT_C" by "FUNCTION_BLOCK CONT_C_ST"). *)
FUNCTION_BLOCK CONT_C
VAR_INPUT
  COM_RST : BOOL := FALSE;       (* complete restart *)
  MAN_ON : BOOL := TRUE;         (* manual value on *)
  PVPER_ON : BOOL := FALSE;      (* process variable peripherie on *)
  P_SEL : BOOL := TRUE;          (* proportional action on *)
  I_SEL : BOOL := TRUE;          (* integral action on *)
  INT_HOLD : BOOL := FALSE;      (* integral action hold *)
  I_ITL_ON : BOOL := FALSE;      (* initialisation of the integral action *)
  D_SEL : BOOL := FALSE;         (* derivative action on *)
  CYCLE : TIME := T#1S;          (* sample time *)
  SP_INT : REAL := 0.0;          (* internal setpoint *)
  PV_IN : REAL := 0.0;           (* process variable in *)
  PV_PER : WORD := 16#0000;      (* process variable peripherie *)
  MAN : REAL := 0.0;             (* manual value *)
  GAIN : REAL := 2.0;            (* proportional gain *)
  TI : TIME := T#20S;            (* reset time *)
  TD : TIME := T#10S;            (* derivative time *)
  TM_LAG : TIME := T#2S;         (* time lag of the derivative action *)
  DEADB_W : REAL := 0.0;         (* dead band width *)
  LMN_HLM : REAL := 100.0;       (* manipulated value high limit *)
  LMN_LLM : REAL := 0.0;         (* manipulated value low limit *)
  PV_FAC : REAL := 1.0;          (* process variable factor *)
  PV_OFF : REAL := 0.0;          (* process variable offset *)
  LMN_FAC : REAL := 1.0;         (* manipulated value factor *)
  LMN_OFF : REAL := 0.0;         (* manipulated value offset *)
  I_ITLVAL : REAL := 0.0;        (* initialisation value of the integral action *)
  DISV : REAL := 0.0;            (* disturbance variable *)
END_VAR
VAR_OUTPUT
  LMN : REAL := 0.0;             (* manipulated value *)
  LMN_PER : WORD := 16#0000;     (* manipulated value peripherie *)
  QLMN_HLM : BOOL := FALSE;      (* high limit of manipulated value reached *)
  QLMN_LLM : BOOL := FALSE;      (* low limit of manipulated value reached *)
  LMN_P : REAL := 0.0;           (* proportional component *)
  LMN_I : REAL := 0.0;           (* integral component *)
  LMN_D : REAL := 0.0;           (* derivative component *)
  PV : REAL := 0.0;              (* process variable *)
  ER : REAL := 0.0;              (* error signal *)
END_VAR
VAR
  sInvAlt : REAL := 0.0;         (* previous GAIN * ER *)
  sIanteilAlt : REAL := 0.0;     (* previous integral component *)
  sRestInt : REAL := 0.0;        (* integral rounding residual *)
  sRestDif : REAL := 0.0;        (* derivative-lag rounding residual *)
  sRueck : REAL := 0.0;          (* derivative-lag feedback state *)
  sLmn : REAL := 0.0;            (* limited manipulated value *)
  sbArwHLmOn : BOOL := FALSE;    (* anti-windup high limit *)
  sbArwLLmOn : BOOL := FALSE;    (* anti-windup low limit *)
  sbILimOn : BOOL := TRUE;       (* (unused) *)
END_VAR
VAR_TEMP
  rCycle : REAL;
  Istwert : REAL;
  ErKp : REAL;
  rTi : REAL;
  rTd : REAL;
  rTmLag : REAL;
  Panteil : REAL;
  Ianteil : REAL;
  Danteil : REAL;
  Diff : REAL;
  Verstaerk : REAL;
  RueckAlt : REAL;
  RueckDiff : REAL;
  dLmn : REAL;
  rVal : REAL;
  gf : REAL;
END_VAR

IF COM_RST THEN
  (* complete restart: statics and outputs to initial values, integral to I_ITLVAL *)
  sIanteilAlt := I_ITLVAL;
  LMN := 0.0;
  QLMN_HLM := FALSE;
  QLMN_LLM := FALSE;
  LMN_P := 0.0;
  LMN_I := 0.0;
  LMN_D := 0.0;
  LMN_PER := 16#0000;
  PV := 0.0;
  ER := 0.0;
  sInvAlt := 0.0;
  sRestInt := 0.0;
  sRestDif := 0.0;
  sRueck := 0.0;
  sLmn := 0.0;
  sbArwHLmOn := FALSE;
  sbArwLLmOn := FALSE;
ELSE
  rCycle := DINT_TO_REAL(TIME_TO_DINT(CYCLE)) / 1000.0;

  (* process variable: peripheral WORD 27648 = 100 %, or PV_IN *)
  Istwert := INT_TO_REAL(WORD_TO_INT(PV_PER)) * 100.0 / 27648.0;
  Istwert := Istwert * PV_FAC + PV_OFF;
  IF NOT PVPER_ON THEN
    Istwert := PV_IN;
  END_IF;
  PV := Istwert;

  (* error with the shifted dead band *)
  ErKp := SP_INT - PV;
  IF ErKp < -DEADB_W THEN
    ER := ErKp + DEADB_W;
  ELSIF ErKp > DEADB_W THEN
    ER := ErKp - DEADB_W;
  ELSE
    ER := 0.0;
  END_IF;
  ErKp := ER * GAIN;

  rTi := DINT_TO_REAL(TIME_TO_DINT(TI)) / 1000.0;
  rTd := DINT_TO_REAL(TIME_TO_DINT(TD)) / 1000.0;
  rTmLag := DINT_TO_REAL(TIME_TO_DINT(TM_LAG)) / 1000.0;
  IF rTi < rCycle * 0.5 THEN
    rTi := rCycle * 0.5;
  END_IF;
  IF rTd < rCycle THEN
    rTd := rCycle;
  END_IF;
  IF rTmLag < rCycle * 0.5 THEN
    rTmLag := rCycle * 0.5;
  END_IF;

  (* P action *)
  IF P_SEL THEN
    Panteil := ErKp;
  ELSE
    Panteil := 0.0;
  END_IF;

  (* I action: trapezoid, rounding residual carried in sRestInt *)
  Ianteil := 0.0;
  IF I_SEL THEN
    IF I_ITL_ON THEN
      Ianteil := I_ITLVAL;
      sRestInt := 0.0;
    ELSIF MAN_ON THEN
      Ianteil := sLmn - Panteil - DISV;
      sRestInt := 0.0;
    ELSE
      Diff := rCycle / rTi * (ErKp + sInvAlt) * 0.5 + sRestInt;
      IF (Diff > 0.0 AND sbArwHLmOn) OR INT_HOLD OR (Diff < 0.0 AND sbArwLLmOn) THEN
        Diff := 0.0;
      END_IF;
      Ianteil := sIanteilAlt + Diff;
      sRestInt := sIanteilAlt - Ianteil + Diff;
    END_IF;
  ELSE
    sRestInt := 0.0;
  END_IF;

  (* D action with the TM_LAG lag, rounding residual carried in sRestDif *)
  Danteil := 0.0;
  IF NOT MAN_ON AND D_SEL THEN
    Verstaerk := rTd / (rCycle * 0.5 + rTmLag);
    Danteil := (ErKp - sRueck) * Verstaerk;
    RueckAlt := sRueck;
    RueckDiff := rCycle / rTd * Danteil + sRestDif;
    sRueck := RueckDiff + RueckAlt;
    sRestDif := RueckAlt - sRueck + RueckDiff;
  ELSE
    sRestDif := 0.0;
    sRueck := ErKp;
  END_IF;

  (* output; anti-windup pulls the integral back (LMN_D is still last cycle's, as in FB41) *)
  dLmn := Panteil + Ianteil + Danteil + DISV;
  IF MAN_ON THEN
    dLmn := MAN;
  ELSIF NOT I_ITL_ON AND I_SEL THEN
    IF Ianteil > LMN_HLM - DISV AND dLmn > LMN_HLM AND dLmn - LMN_D > LMN_HLM THEN
      rVal := Ianteil - (LMN_HLM - DISV);
      gf := dLmn - LMN_HLM;
      IF rVal > gf THEN
        rVal := gf;
      END_IF;
      Ianteil := Ianteil - rVal;
    ELSIF Ianteil < LMN_LLM - DISV AND dLmn < LMN_LLM AND dLmn - LMN_D < LMN_LLM THEN
      rVal := Ianteil - (LMN_LLM - DISV);
      gf := dLmn - LMN_LLM;
      IF rVal < gf THEN
        rVal := gf;
      END_IF;
      Ianteil := Ianteil - rVal;
    END_IF;
  END_IF;

  LMN_P := Panteil;
  LMN_I := Ianteil;
  LMN_D := Danteil;
  sInvAlt := ErKp;
  sIanteilAlt := Ianteil;
  sbArwHLmOn := FALSE;
  sbArwLLmOn := FALSE;

  IF dLmn >= LMN_HLM THEN
    QLMN_HLM := TRUE;
    QLMN_LLM := FALSE;
    dLmn := LMN_HLM;
    sbArwHLmOn := TRUE;
  ELSE
    QLMN_HLM := FALSE;
    IF dLmn <= LMN_LLM THEN
      QLMN_LLM := TRUE;
      dLmn := LMN_LLM;
      sbArwLLmOn := TRUE;
    ELSE
      QLMN_LLM := FALSE;
    END_IF;
  END_IF;

  sLmn := dLmn;
  LMN := sLmn * LMN_FAC + LMN_OFF;
  dLmn := LMN * 276.48;
  IF dLmn >= 32511.0 THEN
    dLmn := 32511.0;
  ELSIF dLmn <= -32512.0 THEN
    dLmn := -32512.0;
  END_IF;
  LMN_PER := INT_TO_WORD(REAL_TO_INT(dLmn));
END_IF;
END_FUNCTION_BLOCK
