#include "gateway/web_state.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "config/loader/json.h"
#include "config/loader/json_reader.h"
#include "modbus/registers.h"

namespace hils::gateway {

using config::JsonQuote;
using config::JsonValue;
using config::ParseJson;
using config::RegisterEntry;
using modbus::DataType;

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  return fmt::format("{}", v);  // shortest round-trip representation
}

namespace {

// Length of the well-formed UTF-8 sequence (RFC 3629) at the start of `s`, 0 if ill-formed.
size_t Utf8Sequence(std::string_view s) {
  const auto b = [&](size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // no overlong forms
    if (c == 0xED) hi = 0x9F;  // no surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (s.size() < n || b(1) < lo || b(1) > hi) return 0;
  for (size_t i = 2; i < n; ++i) {
    if (b(i) < 0x80 || b(i) > 0xBF) return 0;
  }
  return n;
}

// A JSON string of `s`, made valid UTF-8 first: a browser fails a WebSocket whose text frame is
// not (RFC 6455), and would then reconnect to the same event (a map path in a legacy encoding)
// in its first push, again and again.
std::string Q(std::string_view s) {
  std::string valid;
  valid.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const size_t n = Utf8Sequence(s.substr(i));
    if (n == 0) {
      valid += "\xEF\xBF\xBD";  // U+FFFD for each byte that starts no well-formed sequence
      ++i;
    } else {
      valid.append(s.substr(i, n));
      i += n;
    }
  }
  return JsonQuote(valid);
}

bool IsInteger(DataType t) {
  return t == DataType::kInt || t == DataType::kUint || t == DataType::kDint ||
         t == DataType::kUdint;
}

// A decoded register value: an unscaled REAL is exactly a float, so its shortest float text
// is exact and short ("197.1", not "197.10000610351562").
std::string EdgeNumber(const RegisterEntry& e, double v) {
  if (!std::isfinite(v)) return "null";
  if (e.type == DataType::kReal && e.scale == 1.0 && e.offset == 0.0) {
    return fmt::format("{}", static_cast<float>(v));
  }
  return JsonNumber(v);
}

template <size_t N>
std::string Array(const std::array<double, N>& a) {
  std::string s = "[";
  for (size_t i = 0; i < N; ++i) {
    if (i) s += ',';
    s += JsonNumber(a[i]);
  }
  return s + "]";
}

}  // namespace

std::string ClipUtf8(std::string_view s, size_t max_bytes) {
  if (s.size() <= max_bytes) return std::string(s);
  size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;  // not mid-character
  return std::string(s.substr(0, n)) + "\u2026";
}

void WebEventRing::Add(const EventRecord& e) {
  items_.push_back(fmt::format(R"({{"t_s":{},"wall":{},"kind":{},"message":{}}})",
                               JsonNumber(e.sim_time_s), Q(e.wall), Q(e.kind),
                               Q(ClipUtf8(e.message, kWebEventMessageMax))));
  if (items_.size() > kWebEventBacklog) items_.pop_front();
  ++end_;
}

std::string WebEventRing::Json(uint64_t from, uint64_t to) const {
  const uint64_t first = end_ - items_.size();
  from = std::max(from, first);
  to = std::min(to, end_);
  std::string s = "[";
  for (uint64_t i = from; i < to; ++i) {
    if (i > from) s += ',';
    s += items_[i - first];
  }
  return s + "]";
}

std::vector<int> OperatorControls(const config::RegisterMap& map) {
  std::vector<int> out;
  for (size_t i = 0; i < map.entries.size(); ++i) {
    const RegisterEntry& e = map.entries[i];
    if (e.memory || e.access != config::Access::kRW) continue;
    const bool setpoint =
        e.signal == "target_depth" || e.signal == "lowering_speed" || e.signal == "ahc_mode";
    const bool plc_output = e.signal == "valve_cmd" || e.signal == "plc_heartbeat" ||
                            e.signal == "sample_id_echo" || e.signal == "step_request";
    if (setpoint || (e.table == modbus::Table::kCoil && !plc_output)) {
      out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

std::string BuildInfoJson(const WebInfo& info) {
  std::string s =
      fmt::format(R"({{"version":1,"scenario":{},"clock":{},"step_s":{},"modbus":{},"push_hz":{},)"
                  R"("control":{},"scene":)",
                  Q(info.scenario), Q(info.clock), JsonNumber(info.step_s), Q(info.modbus),
                  JsonNumber(info.push_hz), info.control ? "true" : "false");
  if (const sim::SceneInfo* g = info.scene) {
    s += fmt::format(
        R"({{"hull":{{"length_m":{},"beam_m":{},"depth_m":{},"draft_m":{}}},)"
        R"("crane":{{"slew_rad":{},"lower_arm_rad":{},"upper_arm_rad":{},"pedestal_radius_m":{}}},)"
        R"("manifold":{{"length_m":{},"width_m":{},"height_m":{}}},)"
        R"("sea":{{"ramp_s":{},"components":[)",
        JsonNumber(g->hull_length_m), JsonNumber(g->hull_beam_m), JsonNumber(g->hull_depth_m),
        JsonNumber(g->hull_draft_m), JsonNumber(g->crane_slew_rad), JsonNumber(g->lower_arm_rad),
        JsonNumber(g->upper_arm_rad), JsonNumber(g->pedestal_radius_m),
        JsonNumber(g->manifold_length_m), JsonNumber(g->manifold_width_m),
        JsonNumber(g->manifold_height_m), JsonNumber(g->sea.ramp_s));
    for (size_t i = 0; i < g->sea.components.size(); ++i) {
      const auto& c = g->sea.components[i];
      if (i) s += ',';
      s += fmt::format("[{},{},{},{},{}]", JsonNumber(c.amplitude_m), JsonNumber(c.omega_rad_s),
                       JsonNumber(c.k_rad_m), JsonNumber(c.phase_rad), JsonNumber(c.heading_rad));
    }
    s += "]}}";
  } else {
    s += "null";
  }
  s += R"(,"registers":[)";
  bool first = true;
  for (const RegisterEntry& e : info.map->entries) {
    if (e.memory) continue;
    if (!first) s += ',';
    first = false;
    s += fmt::format(
        R"({{"name":{},"table":{},"address":{},"type":{},"unit":{},"access":{},"min":{},)"
        R"("max":{},"signal":{},"description":{}}})",
        Q(e.name), Q(modbus::TableName(e.table)), e.address, Q(modbus::TypeName(e.type)), Q(e.unit),
        e.access == config::Access::kRW ? R"("RW")" : R"("R")", JsonNumber(e.min),
        JsonNumber(e.max), Q(e.signal), Q(e.description));
  }
  s += R"(],"controls":[)";
  for (size_t i = 0; i < info.controls.size(); ++i) {
    const RegisterEntry& e = info.map->entries[info.controls[i]];
    if (i) s += ',';
    s += fmt::format(R"({{"name":{},"unit":{},"min":{},"max":{},"type":{}}})", Q(e.name), Q(e.unit),
                     JsonNumber(e.min), JsonNumber(e.max), Q(modbus::TypeName(e.type)));
  }
  return s + "]}";
}

std::string ValueText(const RegisterEntry& e, double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (modbus::IsBitTable(e.table)) return v != 0.0 ? "1" : "0";
  if (IsInteger(e.type) && e.scale == 1.0 && e.offset == 0.0) return fmt::format("{:.0f}", v);
  return fmt::format("{:.3f}", v);
}

std::string BuildStateHead(long seq, long steps, const sim::SignalFrame& frame,
                           const sim::SceneFrame* scene, const RegisterImage& image,
                           const WebStatus& status) {
  std::string s;
  s.reserve(8192);
  s += fmt::format(R"({{"type":"state","seq":{},"t_s":{},"steps":{},"signals":{{)", seq,
                   JsonNumber(sim::At(frame, sim::Signal::kSimTime)), steps);
  for (int i = 0; i < sim::kSignalCount; ++i) {
    if (i) s += ',';
    s += Q(sim::SignalName(static_cast<sim::Signal>(i)));
    s += ':';
    s += JsonNumber(frame[i]);
  }
  s += "},\"scene\":";
  if (scene) {
    s += R"({"vessel":)" + Array(scene->vessel_pose) + R"(,"crane":[)";
    for (size_t i = 0; i < scene->crane_points.size(); ++i) {
      if (i) s += ',';
      s += Array(scene->crane_points[i]);
    }
    s += R"(],"manifold":)" + Array(scene->manifold) + "}";
  } else {
    s += "null";
  }
  s += R"(,"registers":[)";
  bool first = true;
  const auto& entries = image.map().entries;
  for (const RegisterEntry& e : entries) {
    if (e.memory) continue;
    if (!first) s += ',';
    first = false;
    std::array<uint16_t, 4> words{};  // widest value: LREAL
    const int n = std::min(e.Width(), static_cast<int>(words.size()));
    if (modbus::IsBitTable(e.table)) {
      uint8_t packed = 0;
      image.ReadBits(e.table, e.address, 1, &packed);
      words[0] = packed & 1;
    } else {
      std::array<uint8_t, 8> be{};
      image.ReadRegisters(e.table, e.address, n, be.data());
      for (int i = 0; i < n; ++i) words[i] = Be16(&be[2 * i]);
    }
    const double value =
        modbus::IsBitTable(e.table)
            ? words[0]
            : modbus::DecodeValue(e.Format(), std::span<const uint16_t>(words.data(), n));
    s += fmt::format(R"({{"name":{},"words":[)", Q(e.name));
    for (int i = 0; i < n; ++i) {
      if (i) s += ',';
      s += fmt::format("{}", words[i]);
    }
    s += fmt::format(R"(],"value":{},"text":{}}})", EdgeNumber(e, value), Q(ValueText(e, value)));
  }
  s += fmt::format(
      R"(],"status":{{"modbus_clients":{},"web_clients":{},"safe_state":{},"plant_status":{}}},)"
      R"("events":)",
      status.modbus_clients, status.web_clients, status.safe_state ? "true" : "false",
      status.plant_status);
  return s;
}

ControlResult HandleControlMessage(std::string_view text, const std::string& peer, bool same_origin,
                                   bool control_enabled, const std::vector<int>& controls,
                                   RegisterImage& image) {
  std::string parse_error;
  const auto msg = ParseJson(text, &parse_error);
  std::string id = "null";
  if (msg) {
    if (const JsonValue* v = msg->Get("id")) {
      if (v->is_number()) id = JsonNumber(v->number);
      if (v->is_string()) id = config::JsonQuote(v->string);
    }
  }
  auto refuse = [&](const std::string& what, const std::string& error) {
    return ControlResult{fmt::format(R"({{"type":"ack","id":{},"ok":false,"error":{}}})", id,
                                     config::JsonQuote(error)),
                         fmt::format("{}: {} refused: {}", peer, what, error), false};
  };
  if (!msg || !msg->is_object()) {
    return refuse("message", msg ? "not a JSON object" : "not JSON: " + parse_error);
  }
  const JsonValue* type = msg->Get("type");
  if (!type || !type->is_string() || type->string != "write") {
    return refuse("message", R"(unknown message type (want {"type": "write", ...}))");
  }
  const JsonValue* name_v = msg->Get("name");
  const std::string name = name_v && name_v->is_string() ? name_v->string : "";
  const JsonValue* value_v = msg->Get("value");
  // null stands for NaN (JSON has none), so it meets the same check as a NaN on Modbus.
  const double value =
      value_v && value_v->is_number() ? value_v->number : std::numeric_limits<double>::quiet_NaN();
  // The name as the client sent it, cut: it is echoed in the ack and the events log.
  const std::string shown = name.size() > 64 ? name.substr(0, 64) + "..." : name;
  const std::string what =
      fmt::format("{} = {}", shown.empty() ? "?" : shown,
                  value_v && value_v->is_number() ? JsonNumber(value) : "null");
  if (!control_enabled)
    return refuse(what, "read-only view (start the gateway with --http-control)");
  if (!same_origin) return refuse(what, "write from a page of another site");
  if (!value_v || !(value_v->is_number() || value_v->is_null())) {
    return refuse(what, "\"value\" must be a number");
  }
  int entry = -1;
  std::string allowed;
  for (int e : controls) {
    const auto& re = image.map().entries[e];
    if (re.name == name) entry = e;
    allowed += (allowed.empty() ? "" : ", ") + re.name;
  }
  if (entry < 0) {
    return refuse(what, fmt::format("\"{}\" is not an operator control (allowed: {})", shown,
                                    allowed.empty() ? "none in this map" : allowed));
  }
  std::string reason;
  const Exception exc = image.WriteEdge(entry, value, &reason);
  if (exc != Exception::kNone) {
    return refuse(what, fmt::format("exception {:02X}: {}", static_cast<int>(exc), reason));
  }
  return ControlResult{
      fmt::format(R"({{"type":"ack","id":{},"ok":true}})", id),
      fmt::format("{}: {} {} accepted", peer, what, image.map().entries[entry].unit), true};
}

}  // namespace hils::gateway
