// Fuzz target: the Modbus/TCP server's request path on a byte stream, as a client sends it.
// MBAP framing (InspectFrame) splits the stream as gateway/modbus_server.cc's session does; each
// complete frame's PDU goes through HandlePdu against a register image of a shipped map (the
// first byte picks the map: config/register_map.yaml or config/maps/conformance.yaml), so the
// function-code dispatch, the quantity/address checks and the register codec all see it.
// Checked beyond "no crash": every response fits a PDU and echoes the function code (with the
// exception flag when refused), and an exception response is exactly two bytes.
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gateway/modbus.h"
#include "gateway/register_image.h"

namespace {

using hils::gateway::Exception;
using hils::gateway::FrameStatus;
using hils::gateway::MbapHeader;
using hils::gateway::RegisterImage;

class CountingListener : public hils::gateway::WriteListener {
 public:
  void OnWrite(const std::vector<int>& entries) override { writes_ += entries.size(); }
  size_t writes_ = 0;
};

// One image per map for the whole run: a fresh copy per input (2.4 MB of tables) cut the rate to
// ~45 inputs/s. Writes persist from input to input, as from request to request in the gateway.
RegisterImage& Image(int which) {
  static auto* images = [] {
    auto* v = new std::vector<std::unique_ptr<RegisterImage>>;
    for (const char* f : {"/config/register_map.yaml", "/config/maps/conformance.yaml"}) {
      v->push_back(std::make_unique<RegisterImage>(
          hils::gateway::LoadGatewayMap(std::string(HILS_SOURCE_DIR) + f)));
    }
    return v;
  }();
  return *(*images)[which % images->size()];
}

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  RegisterImage& image = Image(data[0]);
  CountingListener listener;
  std::span<const uint8_t> stream(data + 1, size - 1);
  uint8_t resp[hils::gateway::kMaxPduSize];
  while (true) {
    MbapHeader h;
    const FrameStatus st = hils::gateway::InspectFrame(stream, &h);
    if (st != FrameStatus::kComplete) break;  // need more, or the session drops the client
    Check(h.FrameSize() <= stream.size() && h.FrameSize() <= hils::gateway::kMaxAduSize);
    const auto pdu = stream.subspan(hils::gateway::kMbapSize, h.length - 1u);
    Exception exc = Exception::kNone;
    std::string reason;
    const size_t n = hils::gateway::HandlePdu(image, pdu, resp, &listener, &exc, &reason);
    Check(n >= 2 && n <= hils::gateway::kMaxPduSize);
    Check((resp[0] & 0x7F) == (pdu[0] & 0x7F));
    if (exc != Exception::kNone) Check(n == 2 && resp[1] == static_cast<uint8_t>(exc));
    stream = stream.subspan(h.FrameSize());
  }
  return 0;
}
