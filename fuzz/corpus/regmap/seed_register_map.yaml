# AHC-HILS default register map: the single source of Modbus addresses for the gateway, the
# soft-PLC and the commissioning tools (`hils regmap show`). Addresses are 0-based PDU addresses.
# Values are in the listed edge unit (converted once from the plant's SI signals); REALs are
# IEEE-754 single, ABCD = high word first, as a Siemens S7 MB_CLIENT sends and expects them.
#
# Three gap-free blocks a PLC program exchanges, one request each:
# Input registers 0..39 (FC04): plant outputs, one consistent snapshot of a single plant step;
#   input register 29 is map_version; 32..39 the crane-tip MRU's horizontal motion.
# Holding registers 0..4 (FC03, written by the operator): target_depth, lowering_speed, ahc_mode.
# Holding registers 10..14 (FC16, written by the PLC): valve_cmd, plc_heartbeat, sample_id_echo;
#   step_request at 15 beside them, so a lockstep client writes 10..15 in one request.
# Holding registers 100..139 (FC03): read-only mirror of input registers 0..39, same layout at
#   +100, for clients limited to FC03.
# Holding registers 140..144 (FC03): read-only mirror of the operator set-points 0..4, so one
#   read of holding 100..144 (45 registers; the read part of a lockstep FC23) carries the plant
#   block and the set-points; the gateway copies them from 0..4 on every write.
# Holding registers 200..263 and coils 0..15: unbound PLC scratch memory.
#
# map_version: bump it (and add a `changes:` entry) whenever an address, type or order changes;
# the gateway serves it in input register 29, the TIA export carries it as a constant.
description: AHC-HILS default map (plant outputs as input registers, PLC outputs as holding)
map_version: 4
changes:
  - {version: 1, description: "First layout. Holding 0..10: target_depth 0, lowering_speed 2, valve_cmd 4, plc_heartbeat 6, ahc_mode 7, sample_id_echo 8, step_request 10; input register 29 spare (reads 0)."}
  - {version: 2, description: "Holding registers re-laid in two gap-free blocks: operator set-points 0..4 (target_depth, lowering_speed, ahc_mode) and PLC outputs 10..14 (valve_cmd, plc_heartbeat, sample_id_echo) with step_request at 15. Before, ahc_mode (holding 7) sat between the PLC outputs, so a PLC could not write its outputs in one FC16 without overwriting an operator set-point. Input register 29 (spare) is now map_version, mirrored at holding 129, so a PLC program can check it matches the map."}
  - {version: 3, description: "Input registers 32..39 (mirrored at holding 132..139): the crane tip's horizontal motion from an MRU at the tip (tip_surge, tip_sway, tip_surge_velocity, tip_sway_velocity; heading-fixed frame, high-passed), so the AHC law can pay out the rope the tip's sway over a still load takes up. The plant block grows from 32 to 40 registers (MB_DATA_LEN 40); nothing else moved."}
  - {version: 4, description: "Holding registers 140..144: read-only mirror of the operator set-points 0..4 (target_depth_hr, lowering_speed_hr, ahc_mode_hr), right after the plant mirror 100..139, so a lockstep client reads plant block and set-points in one request of holding 100..144 (45 registers): the read part of one FC23 that also writes its outputs and step_request (10..15), one Modbus transaction per PLC cycle instead of four. Nothing else moved."}
entries:
  # --- plant outputs (input registers, read-only) ---
  - {name: sim_time, table: input_register, address: 0, type: REAL, unit: s, signal: sim_time, description: "Plant time since start"}
  - {name: manifold_depth, table: input_register, address: 2, type: REAL, unit: m, min: -50, max: 500, signal: manifold_depth, description: "Manifold depth below still water, positive down"}
  - {name: manifold_velocity, table: input_register, address: 4, type: REAL, unit: m/s, min: -10, max: 10, signal: manifold_velocity, description: "d(depth)/dt, positive down"}
  - {name: vessel_heave, table: input_register, address: 6, type: REAL, unit: m, min: -20, max: 20, signal: vessel_heave, description: "Vessel heave at midship, up positive"}
  - {name: vessel_roll, table: input_register, address: 8, type: REAL, unit: deg, min: -45, max: 45, signal: vessel_roll, description: "Vessel roll angle"}
  - {name: vessel_pitch, table: input_register, address: 10, type: REAL, unit: deg, min: -45, max: 45, signal: vessel_pitch, description: "Vessel pitch angle"}
  - {name: tip_heave, table: input_register, address: 12, type: REAL, unit: m, min: -20, max: 20, signal: tip_heave, description: "Crane-tip vertical displacement, up positive"}
  - {name: tip_heave_velocity, table: input_register, address: 14, type: REAL, unit: m/s, min: -20, max: 20, signal: tip_heave_velocity, description: "Crane-tip vertical velocity, up positive"}
  - {name: rope_payout, table: input_register, address: 16, type: REAL, unit: m, min: 0, max: 1000, signal: rope_payout, description: "Unstretched rope length paid out"}
  - {name: rope_tension, table: input_register, address: 18, type: REAL, unit: kN, min: 0, max: 20000, signal: rope_tension, description: "Rope tension at the crane tip"}
  - {name: winch_speed, table: input_register, address: 20, type: REAL, unit: m/s, min: -5, max: 5, signal: winch_speed, description: "Rope speed, positive = pay out"}
  - {name: wave_elevation, table: input_register, address: 22, type: REAL, unit: m, min: -20, max: 20, signal: wave_elevation, description: "Wave elevation at the vessel reference point"}
  - {name: load_pressure, table: input_register, address: 24, type: REAL, unit: bar, min: -500, max: 500, signal: load_pressure, description: "Winch motor load pressure"}
  - {name: sample_id, table: input_register, address: 26, type: UDINT, signal: sample_id, description: "Plant step counter, stamped every step; echo it in sample_id_echo"}
  - {name: plant_status, table: input_register, address: 28, type: UINT, signal: plant_status, description: "Bits: 0 running, 1 rope slack, 2 winch at limit, 3 safe state, 4 numeric fault",
     bits: [running, rope_slack, winch_at_limit, safe_state, numeric_fault]}
  - {name: map_version, table: input_register, address: 29, type: UINT, signal: map_version, description: "Version of this register map (map_version in the file); a PLC program checks it matches"}
  - {name: valve_cmd_applied, table: input_register, address: 30, type: REAL, unit: "%", min: -100, max: 100, signal: valve_cmd, description: "Valve command the plant applied this step (0 in safe state)"}
  - {name: tip_surge, table: input_register, address: 32, type: REAL, unit: m, min: -20, max: 20, signal: tip_surge, description: "Crane-tip horizontal displacement along the heading (tip MRU, high-passed: wave-frequency motion)"}
  - {name: tip_sway, table: input_register, address: 34, type: REAL, unit: m, min: -20, max: 20, signal: tip_sway, description: "Crane-tip horizontal displacement to port (tip MRU, high-passed: wave-frequency motion)"}
  - {name: tip_surge_velocity, table: input_register, address: 36, type: REAL, unit: m/s, min: -20, max: 20, signal: tip_surge_velocity, description: "Crane-tip horizontal velocity along the heading (tip MRU, high-passed)"}
  - {name: tip_sway_velocity, table: input_register, address: 38, type: REAL, unit: m/s, min: -20, max: 20, signal: tip_sway_velocity, description: "Crane-tip horizontal velocity to port (tip MRU, high-passed)"}
  # --- operator set-points (holding 0..4, read/write; the PLC reads them with FC03) ---
  - {name: target_depth, table: holding_register, address: 0, type: REAL, unit: m, access: RW, min: 0, max: 400, signal: target_depth, description: "Operator target depth, positive down"}
  - {name: lowering_speed, table: holding_register, address: 2, type: REAL, unit: m/s, access: RW, min: 0, max: 2, signal: lowering_speed, description: "Operator lowering speed, positive down"}
  - {name: ahc_mode, table: holding_register, address: 4, type: UINT, access: RW, min: 0, max: 2, signal: ahc_mode, description: "0 AHC (feed-forward + PID), 1 paper (PID only), 2 off"}
  # --- PLC outputs (holding 10..14, read/write; one FC16), then the lockstep trigger ---
  - {name: valve_cmd, table: holding_register, address: 10, type: REAL, unit: "%", access: RW, min: -100, max: 100, signal: valve_cmd, description: "Winch servo-valve command, positive = pay out"}
  - {name: plc_heartbeat, table: holding_register, address: 12, type: UINT, access: RW, signal: plc_heartbeat, description: "Incremented by the PLC every cycle; watchdog in realtime"}
  - {name: sample_id_echo, table: holding_register, address: 13, type: UDINT, access: RW, signal: sample_id_echo, description: "sample_id the PLC used for this output (loop latency)"}
  - {name: step_request, table: holding_register, address: 15, type: UINT, access: RW, signal: step_request, description: "Lockstep: any write advances the plant one quantum before the reply"}
  # --- FC03 mirror of the plant outputs (holding 100..139 = input 0..39) ---
  - {name: sim_time_hr, table: holding_register, address: 100, type: REAL, unit: s, signal: sim_time, description: "Mirror of input register 0"}
  - {name: manifold_depth_hr, table: holding_register, address: 102, type: REAL, unit: m, min: -50, max: 500, signal: manifold_depth, description: "Mirror of input register 2"}
  - {name: manifold_velocity_hr, table: holding_register, address: 104, type: REAL, unit: m/s, min: -10, max: 10, signal: manifold_velocity, description: "Mirror of input register 4"}
  - {name: vessel_heave_hr, table: holding_register, address: 106, type: REAL, unit: m, min: -20, max: 20, signal: vessel_heave, description: "Mirror of input register 6"}
  - {name: vessel_roll_hr, table: holding_register, address: 108, type: REAL, unit: deg, min: -45, max: 45, signal: vessel_roll, description: "Mirror of input register 8"}
  - {name: vessel_pitch_hr, table: holding_register, address: 110, type: REAL, unit: deg, min: -45, max: 45, signal: vessel_pitch, description: "Mirror of input register 10"}
  - {name: tip_heave_hr, table: holding_register, address: 112, type: REAL, unit: m, min: -20, max: 20, signal: tip_heave, description: "Mirror of input register 12"}
  - {name: tip_heave_velocity_hr, table: holding_register, address: 114, type: REAL, unit: m/s, min: -20, max: 20, signal: tip_heave_velocity, description: "Mirror of input register 14"}
  - {name: rope_payout_hr, table: holding_register, address: 116, type: REAL, unit: m, min: 0, max: 1000, signal: rope_payout, description: "Mirror of input register 16"}
  - {name: rope_tension_hr, table: holding_register, address: 118, type: REAL, unit: kN, min: 0, max: 20000, signal: rope_tension, description: "Mirror of input register 18"}
  - {name: winch_speed_hr, table: holding_register, address: 120, type: REAL, unit: m/s, min: -5, max: 5, signal: winch_speed, description: "Mirror of input register 20"}
  - {name: wave_elevation_hr, table: holding_register, address: 122, type: REAL, unit: m, min: -20, max: 20, signal: wave_elevation, description: "Mirror of input register 22"}
  - {name: load_pressure_hr, table: holding_register, address: 124, type: REAL, unit: bar, min: -500, max: 500, signal: load_pressure, description: "Mirror of input register 24"}
  - {name: sample_id_hr, table: holding_register, address: 126, type: UDINT, signal: sample_id, description: "Mirror of input register 26"}
  - {name: plant_status_hr, table: holding_register, address: 128, type: UINT, signal: plant_status, description: "Mirror of input register 28",
     bits: [running, rope_slack, winch_at_limit, safe_state, numeric_fault]}
  - {name: map_version_hr, table: holding_register, address: 129, type: UINT, signal: map_version, description: "Mirror of input register 29"}
  - {name: valve_cmd_applied_hr, table: holding_register, address: 130, type: REAL, unit: "%", min: -100, max: 100, signal: valve_cmd, description: "Mirror of input register 30"}
  - {name: tip_surge_hr, table: holding_register, address: 132, type: REAL, unit: m, min: -20, max: 20, signal: tip_surge, description: "Mirror of input register 32"}
  - {name: tip_sway_hr, table: holding_register, address: 134, type: REAL, unit: m, min: -20, max: 20, signal: tip_sway, description: "Mirror of input register 34"}
  - {name: tip_surge_velocity_hr, table: holding_register, address: 136, type: REAL, unit: m/s, min: -20, max: 20, signal: tip_surge_velocity, description: "Mirror of input register 36"}
  - {name: tip_sway_velocity_hr, table: holding_register, address: 138, type: REAL, unit: m/s, min: -20, max: 20, signal: tip_sway_velocity, description: "Mirror of input register 38"}
  # --- FC03 mirror of the operator set-points (holding 140..144 = holding 0..4, read-only) ---
  - {name: target_depth_hr, table: holding_register, address: 140, type: REAL, unit: m, min: 0, max: 400, signal: target_depth, description: "Mirror of holding register 0"}
  - {name: lowering_speed_hr, table: holding_register, address: 142, type: REAL, unit: m/s, min: 0, max: 2, signal: lowering_speed, description: "Mirror of holding register 2"}
  - {name: ahc_mode_hr, table: holding_register, address: 144, type: UINT, min: 0, max: 2, signal: ahc_mode, description: "Mirror of holding register 4"}
  # --- PLC scratch memory (unbound) ---
  - {name: plc_scratch, kind: memory, table: holding_register, address: 200, count: 64, description: "Unbound PLC scratch registers"}
  - {name: plc_flags, kind: memory, table: coil, address: 0, count: 16, description: "Unbound PLC scratch bits"}
