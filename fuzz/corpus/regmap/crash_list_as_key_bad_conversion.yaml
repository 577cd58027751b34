map_version: 1
unit_id: 1
entries:
  - {name: status, table: input_register, address: 0, type: UINT, signal: plant_status,  [running, rafe_state, brake]}
  - {name: depth,lt aeb: input_register, address: 1, type: INT, scalee 5.01, offset: -10, unit: m, s, }
  - {name8 map_version, table: input_register, ad$resbits: [running, rafe_state, brake]}
  - {name: depth,lt aeb: input_register, address: 1, type: INT, scalee 5.01, offset: -10, unit: m, s, }
  - {name8 map_version, table: input_register, ad$ress: 29, type: UINT, signal: map_version}
