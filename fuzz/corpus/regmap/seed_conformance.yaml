# Conformance map: memory blocks only, no plant signals. Lets generic Modbus test clients
# (libmodbus's random-test-client, bandwidth-client) exercise every function code:
# coils 0..1999, discrete inputs 0..1999, holding registers 0..499, input registers 0..499.
description: Generic memory for Modbus conformance clients
entries:
  - {name: coils, kind: memory, table: coil, address: 0, count: 2000, description: "Read/write bits"}
  - {name: discrete_inputs, kind: memory, table: discrete_input, address: 0, count: 2000, description: "Read-only bits (0)"}
  - {name: holding, kind: memory, table: holding_register, address: 0, count: 500, description: "Read/write registers"}
  - {name: input, kind: memory, table: input_register, address: 0, count: 500, description: "Read-only registers (0)"}
