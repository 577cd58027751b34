#include "modbus/registers.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace hils::modbus {
namespace {

uint16_t Swap16(uint16_t v) { return static_cast<uint16_t>((v >> 8) | (v << 8)); }
bool SwapsBytes(WordOrder o) { return o == WordOrder::kBADC || o == WordOrder::kDCBA; }
bool SwapsWords(WordOrder o) { return o == WordOrder::kCDAB || o == WordOrder::kDCBA; }

}  // namespace

std::string_view TypeName(DataType t) {
  switch (t) {
    case DataType::kBool:
      return "BOOL";
    case DataType::kInt:
      return "INT";
    case DataType::kUint:
      return "UINT";
    case DataType::kDint:
      return "DINT";
    case DataType::kUdint:
      return "UDINT";
    case DataType::kReal:
      return "REAL";
    case DataType::kLreal:
      return "LREAL";
  }
  return "?";
}

std::string_view WordOrderName(WordOrder w) {
  switch (w) {
    case WordOrder::kABCD:
      return "ABCD";
    case WordOrder::kCDAB:
      return "CDAB";
    case WordOrder::kBADC:
      return "BADC";
    case WordOrder::kDCBA:
      return "DCBA";
  }
  return "?";
}

int TypeWidth(DataType t) {
  switch (t) {
    case DataType::kBool:
    case DataType::kInt:
    case DataType::kUint:
      return 1;
    case DataType::kDint:
    case DataType::kUdint:
    case DataType::kReal:
      return 2;
    case DataType::kLreal:
      return 4;
  }
  return 1;
}

std::pair<double, double> RawRange(DataType t) {
  switch (t) {
    case DataType::kBool:
      return {0, 1};
    case DataType::kInt:
      return {-32768, 32767};
    case DataType::kUint:
      return {0, 65535};
    case DataType::kDint:
      return {-2147483648.0, 2147483647.0};
    case DataType::kUdint:
      return {0, 4294967295.0};
    case DataType::kReal:
      return {-std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    case DataType::kLreal:
      return {-std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  }
  return {0, 0};
}

uint16_t EncodeU16(uint16_t v, WordOrder order) { return SwapsBytes(order) ? Swap16(v) : v; }
uint16_t DecodeU16(uint16_t w, WordOrder order) { return SwapsBytes(order) ? Swap16(w) : w; }

void EncodeU32(uint32_t v, WordOrder order, std::span<uint16_t> out) {
  uint16_t hi = static_cast<uint16_t>(v >> 16), lo = static_cast<uint16_t>(v & 0xFFFF);
  if (SwapsBytes(order)) {
    hi = Swap16(hi);
    lo = Swap16(lo);
  }
  out[0] = SwapsWords(order) ? lo : hi;
  out[1] = SwapsWords(order) ? hi : lo;
}

uint32_t DecodeU32(std::span<const uint16_t> w, WordOrder order) {
  uint16_t hi = SwapsWords(order) ? w[1] : w[0];
  uint16_t lo = SwapsWords(order) ? w[0] : w[1];
  if (SwapsBytes(order)) {
    hi = Swap16(hi);
    lo = Swap16(lo);
  }
  return (static_cast<uint32_t>(hi) << 16) | lo;
}

void EncodeU64(uint64_t v, WordOrder order, std::span<uint16_t> out) {
  for (int i = 0; i < 4; ++i) {
    uint16_t word = static_cast<uint16_t>(v >> (16 * (3 - i)));  // i = 0: most significant
    if (SwapsBytes(order)) word = Swap16(word);
    out[SwapsWords(order) ? 3 - i : i] = word;
  }
}

uint64_t DecodeU64(std::span<const uint16_t> w, WordOrder order) {
  uint64_t v = 0;
  for (int i = 0; i < 4; ++i) {
    uint16_t word = w[SwapsWords(order) ? 3 - i : i];
    if (SwapsBytes(order)) word = Swap16(word);
    v = (v << 16) | word;
  }
  return v;
}

void EncodeValue(const ValueFormat& f, double value, std::span<uint16_t> out) {
  const double raw = (value - f.offset) / f.scale;
  auto saturate = [&](double lo, double hi) {
    if (std::isnan(raw)) return 0.0;
    return std::clamp(std::nearbyint(raw), lo, hi);
  };
  switch (f.type) {
    case DataType::kBool:
    case DataType::kUint:
      out[0] = EncodeU16(static_cast<uint16_t>(saturate(0, 65535)), f.word_order);
      break;
    case DataType::kInt:
      out[0] = EncodeU16(static_cast<uint16_t>(static_cast<int16_t>(saturate(-32768, 32767))),
                         f.word_order);
      break;
    case DataType::kDint:
      EncodeU32(static_cast<uint32_t>(static_cast<int32_t>(saturate(-2147483648.0, 2147483647.0))),
                f.word_order, out);
      break;
    case DataType::kUdint:
      EncodeU32(static_cast<uint32_t>(saturate(0, 4294967295.0)), f.word_order, out);
      break;
    case DataType::kReal:
      EncodeU32(std::bit_cast<uint32_t>(static_cast<float>(raw)), f.word_order, out);
      break;
    case DataType::kLreal:
      EncodeU64(std::bit_cast<uint64_t>(raw), f.word_order, out);
      break;
  }
}

double DecodeValue(const ValueFormat& f, std::span<const uint16_t> w) {
  double raw = 0.0;
  switch (f.type) {
    case DataType::kBool:
    case DataType::kUint:
      raw = DecodeU16(w[0], f.word_order);
      break;
    case DataType::kInt:
      raw = static_cast<int16_t>(DecodeU16(w[0], f.word_order));
      break;
    case DataType::kDint:
      raw = static_cast<int32_t>(DecodeU32(w, f.word_order));
      break;
    case DataType::kUdint:
      raw = DecodeU32(w, f.word_order);
      break;
    case DataType::kReal:
      raw = std::bit_cast<float>(DecodeU32(w, f.word_order));
      break;
    case DataType::kLreal:
      raw = std::bit_cast<double>(DecodeU64(w, f.word_order));
      break;
  }
  return raw * f.scale + f.offset;
}

}  // namespace hils::modbus
