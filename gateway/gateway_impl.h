// Private to gateway/: the gateway's implementation class, shared by its three files:
//   gateway.cc        construction, the clocks and stepping (realtime deadlines, lockstep quanta),
//                     the heartbeat watchdog, recording, KPIs and the summary;
//   modbus_server.cc  the Modbus/TCP server: accept, sessions, framing, requests;
//   web_control.cc    the web view's protocol: state pushes, info, control messages.
// Everything runs on the one event-loop thread (gateway.h), except the atomics.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <boost/asio.hpp>

#include "config/loader/json.h"
#include "gateway/allow_list.h"
#include "gateway/event_log.h"
#include "gateway/gateway.h"
#include "gateway/modbus.h"
#include "gateway/register_image.h"
#include "gateway/web_server.h"
#include "gateway/web_state.h"
#include "sim/results/recorder.h"

namespace hils::gateway {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using sim::Signal;

namespace detail {
inline constexpr int kMaxCatchUpBurst = 50;  // steps per timer callback before yielding to I/O
inline constexpr size_t kReadBufferSize = 4 * kMaxAduSize;

// The plant's status word as bits; a value no uint32 holds (NaN, negative) counts as none.
inline uint32_t StatusBits(double v) {
  return v >= 0.0 && v <= 4294967295.0 ? static_cast<uint32_t>(v) : 0u;
}

inline std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(s * 1e9)));
}
}  // namespace detail

using namespace detail;

class Gateway::Impl : public WriteListener, public WebBackend {
 public:
  Impl(GatewayOptions options, std::unique_ptr<sim::PlantInterface> plant);

  void Run();
  void Stop() {
    asio::post(io_, [this] { Shutdown("stop requested"); });
  }
  GatewayStats Stats() const;
  const std::string& listen_warning() const { return listen_warning_; }
  const sim::RunSummary& Summary() const { return summary_; }
  uint16_t port() const { return acceptor_.local_endpoint().port(); }
  uint16_t http_port() const { return web_ ? web_->port() : 0; }

  // WriteListener: a client write was applied.
  void OnWrite(const std::vector<int>& entries) override;

  // WebBackend: the web view's JSON and control messages.
  std::string InfoJson() override;
  std::string StateJson() override;
  std::string EventsJson(uint64_t from, uint64_t to) override { return web_events_.Json(from, to); }
  std::string OnMessage(std::string_view text, const std::string& peer, bool same_origin) override;
  void OnEvent(std::string_view kind, const std::string& message) override {
    web_clients_ = web_ ? web_->ws_clients() : 0;
    Event(kind, message);
  }

 private:
  class Session;
  friend class Session;

  void Accept();
  void OnAccept(tcp::socket socket);
  void StepOnce();
  void ArmTick();
  void ArmSweep();
  void OnTick();
  void ArmPush();
  void Push();
  std::string StateHead();
  void Shutdown(const std::string& why);
  void CloseSessions(const std::string& why);  // modbus_server.cc
  void OnClientGone(const std::string& peer, const std::string& why);
  void Finish();
  size_t HandleFrame(const MbapHeader& h, const uint8_t* frame, uint8_t* out,
                     const std::string& peer);
  void Event(std::string_view kind, std::string_view msg) { events_.Add(sim_time_s_, kind, msg); }
  /// An accepted Modbus write of an operator set-point: a `write` event when the value changed.
  void OperatorWrite(int entry, double before_si);
  double EntrySi(int entry) const { return entry >= 0 ? image_.GetSi(entry) : 0.0; }

  // Scripted faults (link_faults.cc).
  void UpdateFaults();  // after each plant step: edges, events, link state
  void NoteFaultReaction(std::string_view what);  // safe state entered, valve_cmd written 0
  void FaultEvent(std::string_view message);      // the one sink of fault start/end events
  void AddFaultSummary();                         // counters into summary_.extra (Finish)

  GatewayOptions opt_;
  AllowList allow_;                            // opt_.allow, parsed (throws on a bad entry)
  std::string listen_warning_;                 // non-loopback listen address
  const std::string* writing_peer_ = nullptr;  // the client whose request is being applied
  std::string valve_writer_;                   // the client that last wrote valve_cmd
  std::unique_ptr<sim::PlantInterface> plant_;
  asio::io_context io_{1};  // one thread runs everything
  tcp::acceptor acceptor_;
  asio::steady_timer tick_;
  asio::steady_timer linger_;
  asio::steady_timer sweep_;         // client timeouts
  asio::steady_timer accept_retry_;  // after a failed accept (e.g. out of descriptors)
  std::unique_ptr<asio::signal_set> signals_;
  RegisterImage image_;
  std::list<std::shared_ptr<Session>> sessions_;

  // Web view (event-loop thread only, except the atomics below).
  std::unique_ptr<WebServer> web_;
  asio::steady_timer push_;
  std::chrono::nanoseconds push_period_{};
  Clock::time_point next_push_;
  WebEventRing web_events_;
  std::vector<int> web_controls_;  // entries a web client may write
  long web_seq_ = 0;

  // Plant and clock state (event-loop thread only).
  sim::SignalFrame frame_{};
  sim::PlantCommand cmd_;
  std::chrono::nanoseconds dt_{};
  Clock::time_point t0_, next_deadline_;
  long record_every_steps_ = 1;
  long quantum_steps_ = 1;
  long duration_steps_ = 0;
  long heartbeat_timeout_steps_ = 0;
  long last_heartbeat_step_ = 0;
  double last_heartbeat_ = 0.0;
  double last_echo_ = -1.0;
  double last_mode_ = 0.0;  // ahc_mode as last written (SI), for the write event
  long late_reported_ = 0;
  double max_lateness_ms_ = 0.0;
  double sim_time_s_ = 0.0;
  bool running_ = false;
  bool plant_done_ = false;  // duration reached: no more steps
  bool finished_ = false;
  std::string stop_reason_;

  // Entries the gateway reacts to (-1 when the map has none).
  int valve_entry_, target_entry_, speed_entry_, heartbeat_entry_, echo_entry_, step_entry_,
      mode_entry_;

  // Scripted faults (event-loop thread only).
  uint32_t fault_mask_ = 0;          // bit i = opt_.faults[i] active at the current step
  bool link_silent_ = false;         // link_silence active: requests read, never answered
  double link_delay_ms_ = 0.0;       // link_delay active: added to every reply
  bool request_stepped_ = false;     // the request being handled wrote step_request (exempt)
  double last_valve_written_ = 0.0;  // the valve starts closed
  long replies_silenced_ = 0, replies_delayed_ = 0, fault_closed_ = 0;

  // Recording.
  std::unique_ptr<sim::TimeseriesWriter> csv_;
  EventLog events_;
  sim::RunSummary summary_;

  // Counters readable from any thread.
  std::atomic<long> steps_{0}, late_steps_{0}, requests_{0}, exceptions_{0}, connections_{0},
      refused_{0}, dropped_{0}, safety_events_{0}, safety_exits_{0};
  std::atomic<int> active_{0}, web_clients_{0};
  std::atomic<long> web_pushes_{0};
  std::atomic<bool> safe_{false};
  std::atomic<double> sim_time_atomic_{0.0};
  std::atomic<int64_t> run_start_ns_{0}, run_end_ns_{0};
  // Loop-latency samples as a histogram of whole plant steps (a sample is a whole number of
  // steps): exact percentiles in constant memory. A list of every sample grew 8 bytes per PLC
  // cycle, ~3 MB an hour at 10 ms (bench/soak.sh).
  mutable std::mutex latency_mutex_;
  std::map<long, long> latency_steps_;  // lag in steps -> samples
  long latency_samples_ = 0;
};

}  // namespace hils::gateway
