#include "plc_emulator/runtime/register_map_specs.h"

namespace hils::plc {
namespace {
RegTable ToTable(modbus::Table t) {
  switch (t) {
    case modbus::Table::kCoil:
      return RegTable::kCoil;
    case modbus::Table::kDiscreteInput:
      return RegTable::kDiscreteInput;
    case modbus::Table::kInputRegister:
      return RegTable::kInputRegister;
    case modbus::Table::kHoldingRegister:
      return RegTable::kHoldingRegister;
  }
  return RegTable::kHoldingRegister;
}
RegType ToType(modbus::DataType t) {
  switch (t) {
    case modbus::DataType::kBool:
      return RegType::kBool;
    case modbus::DataType::kInt:
      return RegType::kInt;
    case modbus::DataType::kUint:
      return RegType::kUint;
    case modbus::DataType::kDint:
      return RegType::kDint;
    case modbus::DataType::kUdint:
      return RegType::kUdint;
    case modbus::DataType::kReal:
      return RegType::kReal;
    case modbus::DataType::kLreal:
      return RegType::kLreal;
  }
  return RegType::kUint;
}
WordOrder ToOrder(modbus::WordOrder w) {
  switch (w) {
    case modbus::WordOrder::kABCD:
      return WordOrder::kAbcd;
    case modbus::WordOrder::kCDAB:
      return WordOrder::kCdab;
    case modbus::WordOrder::kBADC:
      return WordOrder::kBadc;
    case modbus::WordOrder::kDCBA:
      return WordOrder::kDcba;
  }
  return WordOrder::kAbcd;
}
}  // namespace

std::vector<RegisterSpec> SpecsFromMap(const config::RegisterMap& map) {
  std::vector<RegisterSpec> out;
  out.reserve(map.entries.size());
  for (const auto& e : map.entries) {
    RegisterSpec s;
    s.name = e.name;
    s.table = ToTable(e.table);
    s.address = e.address;
    s.type = ToType(e.type);
    s.word_order = ToOrder(e.word_order);
    s.scale = e.scale;
    s.offset = e.offset;
    s.writable = e.access == config::Access::kRW;
    s.signal = e.signal;
    s.memory = e.memory;
    s.count = e.Width();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace hils::plc
