#include "gateway/gateway_impl.h"

#include <fmt/format.h>

namespace hils::gateway {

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
  ControlResult r =
      HandleControlMessage(text, peer, same_origin, opt_.http_control, web_controls_, image_);
  if (r.written) OnWrite(image_.touched());
  Event("web-write", r.event);
  return std::move(r.reply);
}

}  // namespace hils::gateway
