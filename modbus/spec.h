// What the Modbus spec fixes, shared by the gateway (server) and the soft-PLC (client): the four
// tables of the data model, the function codes and the per-request quantity limits.
//
// Reference: "MODBUS Application Protocol Specification V1.1b3" (2012), cited as [AP x.y].
// Addresses here are 0-based PDU addresses [AP 4.4], never 1-based Modicon references.
#pragma once

#include <cstdint>
#include <string_view>

namespace hils::modbus {

// The data model's primary tables [AP 4.3]: coils (1 bit, read-write), discrete inputs (1 bit,
// read-only), input registers (16 bit, read-only), holding registers (16 bit, read-write).
enum class Table { kCoil, kDiscreteInput, kInputRegister, kHoldingRegister };

inline constexpr bool IsBitTable(Table t) {
  return t == Table::kCoil || t == Table::kDiscreteInput;
}
/// Coils and holding registers; the other two tables are read-only for clients.
inline constexpr bool IsWritableTable(Table t) {
  return t == Table::kCoil || t == Table::kHoldingRegister;
}
/// "coil", "discrete_input", "input_register", "holding_register" (the register-map spelling).
inline constexpr std::string_view TableName(Table t) {
  switch (t) {
    case Table::kCoil:
      return "coil";
    case Table::kDiscreteInput:
      return "discrete_input";
    case Table::kInputRegister:
      return "input_register";
    case Table::kHoldingRegister:
      return "holding_register";
  }
  return "?";
}

// Function codes [AP 5.1, 6.x].
inline constexpr uint8_t kFcReadCoils = 0x01;               // [AP 6.1]
inline constexpr uint8_t kFcReadDiscreteInputs = 0x02;      // [AP 6.2]
inline constexpr uint8_t kFcReadHoldingRegisters = 0x03;    // [AP 6.3]
inline constexpr uint8_t kFcReadInputRegisters = 0x04;      // [AP 6.4]
inline constexpr uint8_t kFcWriteSingleCoil = 0x05;         // [AP 6.5]
inline constexpr uint8_t kFcWriteSingleRegister = 0x06;     // [AP 6.6]
inline constexpr uint8_t kFcWriteMultipleCoils = 0x0F;      // [AP 6.11]
inline constexpr uint8_t kFcWriteMultipleRegisters = 0x10;  // [AP 6.12]
inline constexpr uint8_t kFcReadWriteMultiple = 0x17;       // [AP 6.17]
inline constexpr uint8_t kExceptionFlag = 0x80;             // [AP 7]: FC + 0x80

// Quantity limits per request.
inline constexpr int kMaxReadBits = 2000;         // 0x07D0 [AP 6.1, 6.2]
inline constexpr int kMaxReadRegisters = 125;     // 0x007D [AP 6.3, 6.4]
inline constexpr int kMaxWriteBits = 1968;        // 0x07B0 [AP 6.11]
inline constexpr int kMaxWriteRegisters = 123;    // 0x007B [AP 6.12]
inline constexpr int kMaxRwReadRegisters = 125;   // 0x007D [AP 6.17]
inline constexpr int kMaxRwWriteRegisters = 121;  // 0x0079 [AP 6.17]

/// Most bits or registers one read (FC01-04) / one write (FC15, FC16) of table `t` may carry.
inline constexpr int MaxReadQuantity(Table t) {
  return IsBitTable(t) ? kMaxReadBits : kMaxReadRegisters;
}
inline constexpr int MaxWriteQuantity(Table t) {
  return IsBitTable(t) ? kMaxWriteBits : kMaxWriteRegisters;
}

// FC05 output values [AP 6.5].
inline constexpr uint16_t kCoilOn = 0xFF00;
inline constexpr uint16_t kCoilOff = 0x0000;

}  // namespace hils::modbus
