// The Modbus/TCP server's protocol pieces: exception codes and MBAP framing. Function codes and
// quantity limits, which the soft-PLC (client) shares, are in modbus/spec.h.
//
// References: "MODBUS Application Protocol Specification V1.1b3" (2012), cited as [AP x.y], and
// "MODBUS Messaging on TCP/IP Implementation Guide V1.0b" (2006), cited as [IG x.y].
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "modbus/spec.h"

namespace hils::gateway {

// Exception codes [AP 7].
enum class Exception : uint8_t {
  kNone = 0x00,
  kIllegalFunction = 0x01,
  kIllegalDataAddress = 0x02,
  kIllegalDataValue = 0x03,
  kServerDeviceFailure = 0x04,
  kGatewayTargetFailed = 0x0B,  // answered when the map pins a unit id and another is asked
};

// MBAP header [IG 3.1.3]: transaction id (2), protocol id (2, = 0), length (2, bytes that
// follow: unit id + PDU), unit id (1). All big-endian.
inline constexpr size_t kMbapSize = 7;
inline constexpr size_t kMaxPduSize = 253;                      // [AP 4.1]
inline constexpr size_t kMaxAduSize = kMbapSize + kMaxPduSize;  // 260 [IG 3.1.3]
inline constexpr uint16_t kMinMbapLength = 2;                   // unit id + function code
inline constexpr uint16_t kMaxMbapLength = 1 + kMaxPduSize;     // 254

struct MbapHeader {
  uint16_t transaction_id = 0;
  uint16_t protocol_id = 0;
  uint16_t length = 0;  // unit id + PDU bytes
  uint8_t unit_id = 0;
  size_t FrameSize() const { return 6 + length; }
};

enum class FrameStatus { kNeedMore, kComplete, kBadProtocol, kBadLength };

/// Looks at the start of a receive buffer: a complete frame, a partial one, or garbage.
/// On kComplete/kNeedMore with >= 7 bytes, `*header` is filled.
FrameStatus InspectFrame(std::span<const uint8_t> buffer, MbapHeader* header);

/// Writes an MBAP header for a response of `pdu_size` bytes into out[0..6].
void WriteMbap(uint16_t transaction_id, uint8_t unit_id, size_t pdu_size, uint8_t* out);

inline uint16_t Be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
inline void PutBe16(uint16_t v, uint8_t* p) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v & 0xFF);
}

}  // namespace hils::gateway
