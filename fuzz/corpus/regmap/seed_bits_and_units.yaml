map_version: 1
unit_id: 1
entries:
  - {name: status, table: input_register, address: 0, type: UINT, signal: plant_status, bits: [running, safe_state, brake]}
  - {name: depth, table: input_register, address: 1, type: INT, scale: 0.01, offset: -10, unit: m, signal: manifold_depth, min: 0, max: 300}
  - {name: valve, table: holding_register, address: 0, type: REAL, word_order: CDAB, unit: "%", signal: valve_cmd, access: RW}
  - {name: scratch, kind: memory, table: coil, address: 0, count: 16}
  - {name: map_version, table: input_register, address: 29, type: UINT, signal: map_version}
