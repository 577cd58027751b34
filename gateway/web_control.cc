#include "gateway/gateway_impl.h"

#include <fmt/format.h>

#include "config/loader/json_reader.h"

namespace hils::gateway {

using config::JsonValue;
using config::ParseJson;

// Push timer: deadlines t0 + n / rate on the steady clock; deadlines missed in a stall are
// skipped (no burst of pushes to catch up).
void Gateway::Impl::ArmPush() {
  if (!running_) return;
  push_.expires_at(next_push_);
  push_.async_wait([this](boost::system::error_code ec) {
    if (ec || !running_) return;
    try {
      Push();
    } catch (const std::exception& e) {
      Event("error", fmt::format("web push: {}", e.what()));
    }
    next_push_ += push_period_;
    if (const auto now = Clock::now(); next_push_ < now) {
      // More than a period behind (a stall): skip the missed deadlines, keep the phase.
      next_push_ += ((now - next_push_) / push_period_ + 1) * push_period_;
    }
    ArmPush();
  });
}

void Gateway::Impl::Push() {
  web_clients_ = web_->ws_clients();
  if (web_clients_ == 0) return;
  ++web_seq_;
  ++web_pushes_;
  web_->Broadcast(WebFrame{std::make_shared<const std::string>(StateHead()), web_events_.end()});
}

std::string Gateway::Impl::StateHead() {
  sim::SceneFrame scene;
  const bool have_scene = plant_->SampleScene(&scene);
  WebStatus status;
  status.modbus_clients = active_;
  status.web_clients = web_ ? web_->ws_clients() : 0;
  status.safe_state = safe_;
  status.plant_status = StatusBits(sim::At(frame_, Signal::kPlantStatus));
  return BuildStateHead(web_seq_, steps_, frame_, have_scene ? &scene : nullptr, image_, status);
}

std::string Gateway::Impl::StateJson() {
  return StateHead() + web_events_.Json(0, web_events_.end()) + "}";
}

std::string Gateway::Impl::InfoJson() {
  WebInfo info;
  for (const auto& [k, v] : opt_.metadata) {
    if (k == "scenario") info.scenario = v;
  }
  info.clock = opt_.clock == ClockMode::kRealtime ? "realtime" : "lockstep";
  info.step_s = plant_->dt_s();
  info.modbus = fmt::format("{}:{}", opt_.listen_address, port());
  info.push_hz = opt_.http_rate_hz;
  info.control = opt_.http_control;
  info.scene = plant_->scene_info();
  info.map = &image_.map();
  info.controls = web_controls_;
  return BuildInfoJson(info);
}

std::string Gateway::Impl::OnMessage(std::string_view text, const std::string& peer,
                                     bool same_origin) {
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
    Event("web-write", fmt::format("{}: {} refused: {}", peer, what, error));
    return fmt::format(R"({{"type":"ack","id":{},"ok":false,"error":{}}})", id,
                       config::JsonQuote(error));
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
  if (!opt_.http_control)
    return refuse(what, "read-only view (start the gateway with --http-control)");
  if (!same_origin) return refuse(what, "write from a page of another site");
  if (!value_v || !(value_v->is_number() || value_v->is_null())) {
    return refuse(what, "\"value\" must be a number");
  }
  int entry = -1;
  std::string allowed;
  for (int e : web_controls_) {
    const auto& re = image_.map().entries[e];
    if (re.name == name) entry = e;
    allowed += (allowed.empty() ? "" : ", ") + re.name;
  }
  if (entry < 0) {
    return refuse(what, fmt::format("\"{}\" is not an operator control (allowed: {})", shown,
                                    allowed.empty() ? "none in this map" : allowed));
  }
  std::string reason;
  const Exception exc = image_.WriteEdge(entry, value, &reason);
  if (exc != Exception::kNone) {
    return refuse(what, fmt::format("exception {:02X}: {}", static_cast<int>(exc), reason));
  }
  OnWrite(image_.touched());
  Event("web-write",
        fmt::format("{}: {} {} accepted", peer, what, image_.map().entries[entry].unit));
  return fmt::format(R"({{"type":"ack","id":{},"ok":true}})", id);
}

}  // namespace hils::gateway
