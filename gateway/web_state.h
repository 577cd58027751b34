// JSON of the live web view (docs/web_view.md): /api/info, state messages, the ring of recent
// events, and which register entries the operator may write from a browser.
//
// A state message is built in two parts so one push serves every client: the head (everything
// up to `"events":`, built once per push from one plant step) and the events array, which
// depends on what each client has already seen (WebEventRing::Json(from, to)).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "config/loader/register_map.h"
#include "gateway/event_log.h"
#include "gateway/register_image.h"
#include "sim/scene.h"
#include "sim/signals.h"

namespace hils::gateway {

/// Events a new client gets (and the ring keeps).
inline constexpr size_t kWebEventBacklog = 50;

/// Longest event message a state message carries, in bytes (longer ones are cut at a character
/// boundary and end in "..." (U+2026)): a web client's write can name any 64 KiB string, and
/// every new client's first push repeats the last kWebEventBacklog events.
inline constexpr size_t kWebEventMessageMax = 300;

/// `s` cut to at most `max_bytes` at a UTF-8 character boundary, plus U+2026 when it was cut.
std::string ClipUtf8(std::string_view s, size_t max_bytes);

/// A JSON number: shortest text that reads back to the same double; null for NaN and inf.
std::string JsonNumber(double v);

/// The last kWebEventBacklog events, each already rendered as a JSON object, numbered from 0.
class WebEventRing {
 public:
  void Add(const EventRecord& e);
  /// Number of events added so far (the next event's number).
  uint64_t end() const { return end_; }
  /// JSON array of events [from, to) still kept (older ones are gone).
  std::string Json(uint64_t from, uint64_t to) const;

 private:
  std::deque<std::string> items_;  // events [end_ - items_.size(), end_)
  uint64_t end_ = 0;
};

/// Entries a web client may write (indices into map.entries, map order): the operator's
/// set-points - RW value entries bound to target_depth, lowering_speed or ahc_mode - and RW
/// value coils (e.g. a brake). Never the PLC's own outputs (valve_cmd, plc_heartbeat,
/// sample_id_echo, step_request) nor memory blocks.
std::vector<int> OperatorControls(const config::RegisterMap& map);

/// Fixed facts for GET /api/info.
struct WebInfo {
  std::string scenario;
  std::string clock;  // "realtime" | "lockstep"
  double step_s = 0.0;
  std::string modbus;  // "HOST:PORT"
  double push_hz = 0.0;
  bool control = false;
  const sim::SceneInfo* scene = nullptr;  // null: "scene": null
  const config::RegisterMap* map = nullptr;
  std::vector<int> controls;  // listed in "controls" (empty without --http-control)
};
std::string BuildInfoJson(const WebInfo& info);

/// Counters shown in a state message's "status".
struct WebStatus {
  int modbus_clients = 0;
  int web_clients = 0;
  bool safe_state = false;
  uint32_t plant_status = 0;
};

/// The head of a state message, ending in `"events":` (append an events array and "}").
/// `registers`: one per value entry of the image's map (memory blocks left out), with the words
/// exactly as a Modbus read of the entry returns them.
std::string BuildStateHead(long seq, long steps, const sim::SignalFrame& frame,
                           const sim::SceneFrame* scene, const RegisterImage& image,
                           const WebStatus& status);

/// How the page shows a value of `e`: "0"/"1" for bits, an integer for unscaled integer types,
/// else three decimals; "NaN"/"inf" spelled out.
std::string ValueText(const config::RegisterEntry& e, double edge_value);

/// What a web client's control message did (Gateway::Impl::OnMessage sends `reply`, logs `event`
/// as "web-write", and after a write tells the lockstep clock and the PLC-output bookkeeping).
struct ControlResult {
  std::string reply;     // the ack: {"type":"ack","id":...,"ok":true|false[,"error":...]}
  std::string event;     // "peer: name = value accepted" or "... refused: why"
  bool written = false;  // the value was applied: image.touched() holds the entries
};

/// A WebSocket client's text message, {"type": "write", "name": N, "value": V, "id": I}
/// (docs/web_view.md): V is written to `image` through RegisterImage::WriteEdge when writes are
/// enabled (`control_enabled`, --http-control), the page is of the same site, and N names one of
/// the `controls` entries. Anything else is refused with the reason in the ack.
ControlResult HandleControlMessage(std::string_view text, const std::string& peer, bool same_origin,
                                   bool control_enabled, const std::vector<int>& controls,
                                   RegisterImage& image);

}  // namespace hils::gateway
