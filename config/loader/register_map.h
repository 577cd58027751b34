// The Modbus register map: the single source of addresses for the gateway, the soft-PLC and the
// tools (docs/architecture.md "Register map").
//
// A map is a list of entries, each bound to a plant signal, plus unbound memory blocks. Values on
// the wire are in the entry's edge unit (deg, kN, %, ...), optionally integer-scaled:
//   edge  = raw * scale + offset          (raw = the register's integer or IEEE value)
//   edge  = si * UnitFactor(unit)          (one conversion table, UnitFactor below)
// 32/64-bit values span 2/4 consecutive registers in the entry's word order (ABCD = Siemens,
// high word first, big-endian bytes). Nothing here depends on sim/: signal names are checked
// against a list the caller passes in.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hils::config {

enum class Table { kCoil, kDiscreteInput, kInputRegister, kHoldingRegister };
enum class DataType { kBool, kInt, kUint, kDint, kUdint, kReal, kLreal };
/// Byte order of a multi-byte value. Bytes A..D are big-endian (A = most significant).
/// ABCD: high word first (Siemens); CDAB: low word first; BADC: bytes swapped in each word;
/// DCBA: fully little-endian. For LREAL the same rule extends to 4 words / 8 bytes.
enum class WordOrder { kABCD, kCDAB, kBADC, kDCBA };
enum class Access { kR, kRW };

std::string_view TableName(Table t);    // "coil", "discrete_input", ...
std::string_view TypeName(DataType t);  // "BOOL", "REAL", ...
std::string_view WordOrderName(WordOrder w);
bool IsBitTable(Table t);
/// Registers (or bits, in bit tables) one value of `t` occupies.
int TypeWidth(DataType t);

/// One mapped value or one unbound memory block.
struct RegisterEntry {
  std::string name;
  Table table = Table::kHoldingRegister;
  int address = 0;  // 0-based PDU address
  DataType type = DataType::kUint;
  WordOrder word_order = WordOrder::kABCD;
  double scale = 1.0;  // edge = raw * scale + offset
  double offset = 0.0;
  std::string unit;  // edge unit; "" = dimensionless
  Access access = Access::kR;
  double min = 0.0;  // edge units; writes outside [min, max] are refused
  double max = 0.0;
  std::string description;
  std::string signal;   // bound plant signal; empty for memory blocks
  bool memory = false;  // unbound memory block of `count` registers/bits (type is UINT/BOOL)
  int count = 1;
  int line = 0;  // source line, for messages

  /// Registers or bits occupied: TypeWidth(type) for values, count for memory blocks.
  int Width() const { return memory ? count : TypeWidth(type); }
  int End() const { return address + Width(); }  // one past the last address
};

/// A loaded map. Entries are in file order.
struct RegisterMap {
  std::string file;
  std::optional<int> unit_id;  // pinned unit id; nullopt = answer any
  std::vector<RegisterEntry> entries;

  const RegisterEntry* Find(std::string_view name) const;
  const RegisterEntry* FindBySignal(std::string_view signal) const;
};

/// Signal names the map may bind, with each one's SI unit ("m", "rad", "N", "1"...).
struct KnownSignal {
  std::string name;
  std::string si_unit;
};

/// Parses a map file. Syntax and per-field errors throw ConfigError "file:line: key: message".
RegisterMap ParseRegisterMap(const std::string& path);
RegisterMap ParseRegisterMapString(const std::string& text, const std::string& name);

/// Cross-entry checks: overlaps, types vs tables, duplicate names/signals, min/max vs the raw
/// range, units vs the signal's SI unit, unknown signals (skipped when `known` is empty).
/// Returns every problem as "file:line: message"; empty when the map is valid.
std::vector<std::string> Validate(const RegisterMap& map, const std::vector<KnownSignal>& known);

/// ParseRegisterMap + Validate; throws ConfigError with all messages (one per line).
RegisterMap LoadRegisterMap(const std::string& path, const std::vector<KnownSignal>& known);

/// The one unit table: edge = si * UnitFactor(unit). nullopt for an unknown unit.
/// E.g. "%" is 100 (fraction -> percent), "deg" 180/pi, "kN" 1e-3, "mm" 1e3.
std::optional<double> UnitFactor(std::string_view unit);
/// SI unit that `unit` converts from ("deg" -> "rad", "kN" -> "N", "%" -> "1").
std::optional<std::string_view> UnitBase(std::string_view unit);

/// SI value -> edge value (entry unit) and back.
double SiToEdge(const RegisterEntry& e, double si);
double EdgeToSi(const RegisterEntry& e, double edge);

/// Raw range of the entry's type in edge units, e.g. INT with scale 0.1: [-3276.8, 3276.7].
std::pair<double, double> EdgeRange(const RegisterEntry& e);

/// Encodes an SI value into TypeWidth(type) registers (saturating integers to their range,
/// rounding to nearest). `out` must hold Width() words. Not for bit tables.
void EncodeSi(const RegisterEntry& e, double si, std::span<uint16_t> out);
/// Encodes an edge-unit value (already converted from SI).
void EncodeEdge(const RegisterEntry& e, double edge, std::span<uint16_t> out);
/// Decodes registers into an edge-unit value.
double DecodeEdge(const RegisterEntry& e, std::span<const uint16_t> words);
/// Decodes registers into an SI value.
double DecodeSi(const RegisterEntry& e, std::span<const uint16_t> words);

/// Low-level word-order helpers (exposed for tests and tools).
void EncodeU32(uint32_t v, WordOrder order, std::span<uint16_t> out);
uint32_t DecodeU32(std::span<const uint16_t> w, WordOrder order);
void EncodeU64(uint64_t v, WordOrder order, std::span<uint16_t> out);
uint64_t DecodeU64(std::span<const uint16_t> w, WordOrder order);
uint16_t EncodeU16(uint16_t v, WordOrder order);
uint16_t DecodeU16(uint16_t w, WordOrder order);

/// 1-based Modicon reference (00001/10001/30001/40001 + address; 6 digits past 9999).
std::string ModiconAddress(Table t, int address);
/// Siemens MB_CLIENT MB_DATA_ADDR for MB_MODE 0/1, or nullopt when out of its range.
std::optional<long> SiemensDataAddress(Table t, int address);

}  // namespace hils::config
