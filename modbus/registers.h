// Typed values in Modbus registers: the IEC 61131-3 data types a register map uses, the word
// orders of multi-register values, and the one register codec (gateway, soft-PLC and tools).
//
// Conventions:
// - A register is 16 bits, sent big-endian on the wire [AP 4.2]. 32/64-bit values span 2/4
//   consecutive registers. Word order names the sequence of the value's bytes A B C D
//   (A = most significant) in the registers: ABCD = high word first, big-endian bytes (Siemens
//   S7, the default); CDAB = low word first; BADC = bytes swapped in each word; DCBA = fully
//   little-endian. For 64-bit values the same rule extends to 4 words / 8 bytes; a 16-bit value
//   swaps its bytes under BADC and DCBA.
// - Values are packed here, never with libmodbus's modbus_set_float_* / modbus_get_float_*
//   helpers: Debian's libmodbus 3.1.6 gets their word order wrong.
// - value = raw * scale + offset, where raw is the register's integer or IEEE-754 value. Encoding
//   an integer type rounds raw to nearest (std::nearbyint) and saturates it to the type's range;
//   NaN encodes as 0. REAL narrows to float. BOOL in registers (which a valid map never has)
//   encodes like UINT; bits in coils/discrete inputs do not go through this codec.
// - Units are not this library's business: values are in whatever unit the map entry declares.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <utility>

namespace hils::modbus {

enum class DataType { kBool, kInt, kUint, kDint, kUdint, kReal, kLreal };
enum class WordOrder { kABCD, kCDAB, kBADC, kDCBA };

std::string_view TypeName(DataType t);  // "BOOL", "INT", "UINT", "DINT", "UDINT", "REAL", "LREAL"
std::string_view WordOrderName(WordOrder w);  // "ABCD", ...
/// Registers (or bits, in bit tables) one value of `t` occupies: 1, 2 (DINT/UDINT/REAL), 4 (LREAL).
int TypeWidth(DataType t);
/// Raw (unscaled) range of `t`: integers their two's-complement/unsigned range, REAL/LREAL
/// +-FLT_MAX/DBL_MAX, BOOL [0, 1].
std::pair<double, double> RawRange(DataType t);

/// How one value sits in its registers.
struct ValueFormat {
  DataType type = DataType::kUint;
  WordOrder word_order = WordOrder::kABCD;
  double scale = 1.0;  // value = raw * scale + offset; never 0
  double offset = 0.0;
};

/// Encodes `value` into TypeWidth(format.type) registers of `out` (rounding and saturating
/// integers, see above). `out` must hold that many words.
void EncodeValue(const ValueFormat& format, double value, std::span<uint16_t> out);
/// Decodes TypeWidth(format.type) registers of `words` into a value.
double DecodeValue(const ValueFormat& format, std::span<const uint16_t> words);

/// Word-order packing of raw 16/32/64-bit patterns (`out`/`w` hold 1/2/4 words).
uint16_t EncodeU16(uint16_t v, WordOrder order);
uint16_t DecodeU16(uint16_t w, WordOrder order);
void EncodeU32(uint32_t v, WordOrder order, std::span<uint16_t> out);
uint32_t DecodeU32(std::span<const uint16_t> w, WordOrder order);
void EncodeU64(uint64_t v, WordOrder order, std::span<uint16_t> out);
uint64_t DecodeU64(std::span<const uint16_t> w, WordOrder order);

}  // namespace hils::modbus
