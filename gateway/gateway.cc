#include "gateway/gateway.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <list>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/asio.hpp>

#include "config/loader/json.h"
#include "gateway/event_log.h"
#include "gateway/modbus.h"
#include "gateway/register_image.h"
#include "gateway/web_json.h"
#include "gateway/web_server.h"
#include "gateway/web_state.h"
#include "sim/results/recorder.h"

namespace hils::gateway {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using sim::Signal;

namespace {
constexpr int kMaxCatchUpBurst = 50;  // steps per timer callback before yielding to I/O
constexpr size_t kReadBufferSize = 4 * kMaxAduSize;
constexpr long kMaxLatencySamples = 10'000'000;

// The plant's status word as bits; a value no uint32 holds (NaN, negative) counts as none.
uint32_t StatusBits(double v) {
  return v >= 0.0 && v <= 4294967295.0 ? static_cast<uint32_t>(v) : 0u;
}

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(s * 1e9)));
}
}  // namespace

std::pair<std::string, uint16_t> ParseListen(const std::string& s) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos) return {s, 1502};
  const std::string host = s.substr(0, colon), port = s.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (host.empty() || port.empty() || *end != '\0' || p < 0 || p > 65535) {
    throw std::invalid_argument(fmt::format("bad listen address \"{}\" (want HOST:PORT)", s));
  }
  // "[::1]:1502": the brackets only delimit an IPv6 address from the port.
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    return {host.substr(1, host.size() - 2), static_cast<uint16_t>(p)};
  }
  return {host, static_cast<uint16_t>(p)};
}

class Gateway::Impl : public WriteListener, public WebBackend {
 public:
  Impl(GatewayOptions options, std::unique_ptr<sim::PlantInterface> plant);

  void Run();
  void Stop() {
    asio::post(io_, [this] { Shutdown("stop requested"); });
  }
  GatewayStats Stats() const;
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
  void Finish();
  size_t HandleFrame(const MbapHeader& h, const uint8_t* frame, uint8_t* out,
                     const std::string& peer);
  void Event(std::string_view kind, std::string_view msg) { events_.Add(sim_time_s_, kind, msg); }
  double EntrySi(int entry) const { return entry >= 0 ? image_.GetSi(entry) : 0.0; }

  GatewayOptions opt_;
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

  // Recording.
  std::unique_ptr<sim::TimeseriesWriter> csv_;
  EventLog events_;
  sim::RunSummary summary_;

  // Counters readable from any thread.
  std::atomic<long> steps_{0}, late_steps_{0}, requests_{0}, exceptions_{0}, connections_{0},
      refused_{0}, dropped_{0}, safety_events_{0};
  std::atomic<int> active_{0}, web_clients_{0};
  std::atomic<long> web_pushes_{0};
  std::atomic<bool> safe_{false};
  std::atomic<double> sim_time_atomic_{0.0};
  std::atomic<int64_t> run_start_ns_{0}, run_end_ns_{0};
  mutable std::mutex latency_mutex_;
  std::vector<double> latency_ms_;
};

// One client connection. Reads whole MBAP frames (pipelined requests are answered in order),
// drops the client on bad framing, half a frame pending too long, or idleness (checked by the
// gateway's sweep timer, so a request costs no timer operations).
class Gateway::Impl::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Impl* gw, tcp::socket socket, std::string peer)
      : gw_(gw), socket_(std::move(socket)), peer_(std::move(peer)) {
    wbuf_.reserve(kReadBufferSize);
    last_activity_ = Clock::now();
  }

  void Start() {
    boost::system::error_code ec;
    socket_.set_option(tcp::no_delay(true), ec);
    socket_.non_blocking(true, ec);
    Read();
  }

  void Close(const std::string& why, bool dropped) {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ec;
    socket_.shutdown(tcp::socket::shutdown_both, ec);
    socket_.close(ec);
    if (dropped) ++gw_->dropped_;
    --gw_->active_;
    gw_->Event("disconnect", fmt::format("{}: {}", peer_, why));
    auto self = shared_from_this();
    gw_->sessions_.remove(self);
  }

  /// Drops the client if half a frame has waited too long or it has been idle too long.
  void CheckTimeouts(Clock::time_point now) {
    if (closed_) return;
    const double frame_s = gw_->opt_.frame_timeout_s, idle_s = gw_->opt_.idle_timeout_s;
    if (rlen_ > 0 && frame_s > 0 && now - partial_since_ > Seconds(frame_s)) {
      Close(fmt::format("half a frame ({} bytes) pending for more than {} s", rlen_, frame_s),
            true);
    } else if (idle_s > 0 && now - last_activity_ > Seconds(idle_s)) {
      Close(fmt::format("idle for more than {} s", idle_s), true);
    }
  }

 private:
  void Read() {
    if (closed_) return;
    socket_.async_read_some(asio::buffer(rbuf_.data() + rlen_, rbuf_.size() - rlen_),
                            [self = shared_from_this()](boost::system::error_code ec, size_t n) {
                              try {
                                self->OnRead(ec, n);
                              } catch (const std::exception& e) {
                                self->Close(fmt::format("internal error: {}", e.what()), true);
                              } catch (...) {
                                self->Close("internal error", true);
                              }
                            });
  }

  void OnRead(boost::system::error_code ec, size_t n) {
    if (closed_) return;
    if (ec) {
      Close(ec == asio::error::eof ? "closed by client" : ec.message(), false);
      return;
    }
    const auto now = Clock::now();
    last_activity_ = now;
    if (rlen_ == 0) partial_since_ = now;
    rlen_ += n;
    size_t pos = 0;
    MbapHeader h;
    while (true) {
      const auto st = InspectFrame({rbuf_.data() + pos, rlen_ - pos}, &h);
      if (st == FrameStatus::kNeedMore) break;
      if (st == FrameStatus::kBadProtocol || st == FrameStatus::kBadLength) {
        Close(st == FrameStatus::kBadProtocol
                  ? fmt::format("protocol id {} (must be 0)", h.protocol_id)
                  : fmt::format("MBAP length {} outside 2..254", h.length),
              true);
        return;
      }
      const size_t start = wbuf_.size();
      wbuf_.resize(start + kMaxAduSize);
      const size_t out = gw_->HandleFrame(h, rbuf_.data() + pos, wbuf_.data() + start, peer_);
      wbuf_.resize(start + out);
      pos += h.FrameSize();
      if (!gw_->running_) break;
    }
    if (pos > 0) {
      std::memmove(rbuf_.data(), rbuf_.data() + pos, rlen_ - pos);
      rlen_ -= pos;
      partial_since_ = now;  // what is left started arriving with this read
    }
    if (wbuf_.empty()) {
      Read();
      return;
    }
    // Responses are small: try to send them right away, and only wait for the socket when
    // the kernel buffer is full (a slow reader then only delays itself).
    boost::system::error_code wec;
    const size_t sent = socket_.write_some(asio::buffer(wbuf_), wec);
    if (wec && wec != asio::error::would_block && wec != asio::error::try_again) {
      Close(wec.message(), false);
      return;
    }
    if (sent == wbuf_.size()) {
      wbuf_.clear();
      Read();
      return;
    }
    wbuf_.erase(wbuf_.begin(), wbuf_.begin() + static_cast<std::ptrdiff_t>(sent));
    asio::async_write(socket_, asio::buffer(wbuf_),
                      [self = shared_from_this()](boost::system::error_code ec, size_t) {
                        self->wbuf_.clear();
                        if (ec) {
                          self->Close(ec.message(), false);
                          return;
                        }
                        self->Read();
                      });
  }

  Impl* gw_;
  tcp::socket socket_;
  std::string peer_;
  std::array<uint8_t, kReadBufferSize> rbuf_{};
  size_t rlen_ = 0;
  std::vector<uint8_t> wbuf_;
  Clock::time_point last_activity_, partial_since_;
  bool closed_ = false;
};

void Gateway::Impl::ArmSweep() {
  if (!running_) return;
  double period_s = 0.25;
  if (opt_.frame_timeout_s > 0) period_s = std::min(period_s, opt_.frame_timeout_s / 4);
  if (opt_.idle_timeout_s > 0) period_s = std::min(period_s, opt_.idle_timeout_s / 4);
  sweep_.expires_after(Seconds(std::max(period_s, 0.005)));
  sweep_.async_wait([this](boost::system::error_code ec) {
    if (ec || !running_) return;
    const auto now = Clock::now();
    auto sessions = sessions_;  // CheckTimeouts may remove from the list
    for (auto& s : sessions) s->CheckTimeouts(now);
    ArmSweep();
  });
}

Gateway::Impl::Impl(GatewayOptions options, std::unique_ptr<sim::PlantInterface> plant)
    : opt_(std::move(options)),
      plant_(std::move(plant)),
      acceptor_(io_),
      tick_(io_),
      linger_(io_),
      sweep_(io_),
      accept_retry_(io_),
      image_(opt_.map),
      push_(io_) {
  if (!plant_) throw std::invalid_argument("gateway: no plant");
  const double dt = plant_->dt_s();
  if (!(dt > 0)) throw std::invalid_argument("gateway: plant step must be > 0");
  dt_ = Seconds(dt);
  record_every_steps_ = std::max(1L, std::lround(opt_.record_every_s / dt));
  quantum_steps_ = std::max(1L, std::lround(opt_.quantum_s / dt));
  duration_steps_ = opt_.duration_s > 0 ? std::lround(opt_.duration_s / dt) : 0;
  heartbeat_timeout_steps_ =
      opt_.heartbeat_timeout_s > 0 ? std::max(1L, std::lround(opt_.heartbeat_timeout_s / dt)) : 0;

  valve_entry_ = image_.WritableEntry(Signal::kValveCmd);
  target_entry_ = image_.WritableEntry(Signal::kTargetDepth);
  speed_entry_ = image_.WritableEntry(Signal::kLoweringSpeed);
  heartbeat_entry_ = image_.WritableEntry(Signal::kPlcHeartbeat);
  echo_entry_ = image_.WritableEntry(Signal::kSampleIdEcho);
  step_entry_ = image_.WritableEntry(Signal::kStepRequest);
  mode_entry_ = image_.WritableEntry(Signal::kAhcMode);
  if (opt_.clock == ClockMode::kLockstep && step_entry_ < 0) {
    throw std::invalid_argument("gateway: lockstep needs a writable step_request entry in the map");
  }

  // Initial set-points from the scenario.
  cmd_.target_depth_m = plant_->initial_target_depth_m();
  cmd_.lowering_speed_mps = plant_->initial_lowering_speed_mps();
  if (target_entry_ >= 0) image_.SetSi(target_entry_, cmd_.target_depth_m);
  if (speed_entry_ >= 0) image_.SetSi(speed_entry_, cmd_.lowering_speed_mps);
  frame_ = plant_->Sample();
  sim::At(frame_, Signal::kSampleId) = 0;
  image_.Publish(frame_);
  sim_time_s_ = sim::At(frame_, Signal::kSimTime);

  const tcp::endpoint ep(asio::ip::make_address(opt_.listen_address), opt_.port);
  acceptor_.open(ep.protocol());
  acceptor_.set_option(tcp::acceptor::reuse_address(true));
  acceptor_.bind(ep);
  acceptor_.listen(asio::socket_base::max_listen_connections);

  if (!opt_.http_listen.empty()) {
    if (!(opt_.http_rate_hz >= 1.0 && opt_.http_rate_hz <= 100.0)) {
      throw std::invalid_argument(
          fmt::format("gateway: http_rate_hz {} outside 1..100", opt_.http_rate_hz));
    }
    if (opt_.http_listen.find(':') == std::string::npos) {
      throw std::invalid_argument(
          fmt::format("bad web view address \"{}\" (want HOST:PORT)", opt_.http_listen));
    }
    const auto [host, http_port] = ParseListen(opt_.http_listen);
    WebServerOptions w;
    w.address = host;
    w.port = http_port;
    w.web_root = opt_.web_root;
    web_ = std::make_unique<WebServer>(io_, std::move(w), this);
    push_period_ = Seconds(1.0 / opt_.http_rate_hz);
    if (opt_.http_control) web_controls_ = OperatorControls(opt_.map);
    events_.SetObserver([this](const EventRecord& e) { web_events_.Add(e); });
  }

  if (!opt_.out_dir.empty()) {
    auto meta = opt_.metadata;
    meta.emplace_back("source", "hils gateway");
    meta.emplace_back("clock", opt_.clock == ClockMode::kRealtime ? "realtime" : "lockstep");
    meta.emplace_back("step_s", fmt::format("{}", dt));
    csv_ = std::make_unique<sim::TimeseriesWriter>(opt_.out_dir, meta);
    events_.Open(opt_.out_dir);
  }
  for (const auto& [k, v] : opt_.metadata) summary_.metadata[k] = v;
  summary_.metadata["clock"] = opt_.clock == ClockMode::kRealtime ? "realtime" : "lockstep";
  summary_.metadata["map"] = opt_.map.file;
  summary_.metadata["listen"] = fmt::format("{}:{}", opt_.listen_address, port());
  summary_.evaluation_start_s = opt_.evaluation_start_s;
  summary_.lowering = cmd_.lowering_speed_mps > 0;
  Event("start",
        fmt::format("listening on {}:{}, clock {}, map {}, step {} s{}", opt_.listen_address,
                    port(), summary_.metadata["clock"], opt_.map.file, dt,
                    web_ ? fmt::format(", web view on port {} ({})", web_->port(),
                                       opt_.http_control ? "control" : "read-only")
                         : std::string()));
}

void Gateway::Impl::Run() {
  run_start_ns_ = Clock::now().time_since_epoch().count();
  running_ = true;
  if (opt_.handle_signals) {
    signals_ = std::make_unique<asio::signal_set>(io_, SIGINT, SIGTERM);
    signals_->async_wait([this](boost::system::error_code ec, int sig) {
      if (!ec) Shutdown(fmt::format("signal {}", sig));
    });
  }
  Accept();
  ArmSweep();
  if (web_) {
    web_->Start();
    next_push_ = Clock::now() + push_period_;
    ArmPush();
  }
  if (opt_.clock == ClockMode::kRealtime) {
    t0_ = Clock::now();
    next_deadline_ = t0_ + dt_;
    ArmTick();
  }
  while (true) {
    try {
      io_.run();
      break;
    } catch (const std::exception& e) {  // defensive: handlers catch their own errors
      Event("error", e.what());
      if (!running_) break;
    }
  }
  Finish();
}

void Gateway::Impl::Accept() {
  acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
    if (ec) {
      // The connection stays in the backlog (EMFILE, ENFILE, ENOBUFS): an immediate retry would
      // fail again at once and spin the plant's thread, so wait a little.
      if (running_ && ec != asio::error::operation_aborted) {
        accept_retry_.expires_after(std::chrono::milliseconds(100));
        accept_retry_.async_wait([this](boost::system::error_code wec) {
          if (!wec && running_) Accept();
        });
      }
      return;
    }
    try {
      OnAccept(std::move(socket));
    } catch (const std::exception& e) {
      Event("error", fmt::format("accept: {}", e.what()));
    }
    if (running_) Accept();
  });
}

void Gateway::Impl::OnAccept(tcp::socket socket) {
  boost::system::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  if (ec) return;
  auto addr = remote.address();
  if (addr.is_v6() && addr.to_v6().is_v4_mapped()) {
    addr = asio::ip::make_address_v4(asio::ip::v4_mapped, addr.to_v6());
  }
  const std::string ip = addr.to_string();
  const std::string peer = fmt::format("{}:{}", ip, remote.port());
  if (!opt_.allow.empty() &&
      std::find(opt_.allow.begin(), opt_.allow.end(), ip) == opt_.allow.end()) {
    ++refused_;
    Event("refused", fmt::format("{}: not in --allow", peer));
    socket.close(ec);
    return;
  }
  if (active_ >= opt_.max_clients) {
    ++refused_;
    Event("refused", fmt::format("{}: {} clients already connected (max)", peer, active_.load()));
    socket.close(ec);
    return;
  }
  ++connections_;
  ++active_;
  Event("connect", peer);
  auto s = std::make_shared<Session>(this, std::move(socket), peer);
  sessions_.push_back(s);
  s->Start();
}

size_t Gateway::Impl::HandleFrame(const MbapHeader& h, const uint8_t* frame, uint8_t* out,
                                  const std::string& peer) {
  ++requests_;
  const uint8_t* pdu = frame + kMbapSize;
  const size_t pdu_len = h.length - 1;
  Exception exc = Exception::kNone;
  std::string reason;
  size_t n = 0;
  if (image_.map().unit_id && *image_.map().unit_id != h.unit_id) {
    out[kMbapSize] = static_cast<uint8_t>(pdu[0] | modbus::kExceptionFlag);
    out[kMbapSize + 1] = static_cast<uint8_t>(Exception::kGatewayTargetFailed);
    exc = Exception::kGatewayTargetFailed;
    reason = fmt::format("unit id {} (map pins {})", h.unit_id, *image_.map().unit_id);
    n = 2;
  } else {
    try {
      n = HandlePdu(image_, {pdu, pdu_len}, out + kMbapSize, this, &exc, &reason);
    } catch (const std::exception& e) {
      out[kMbapSize] = static_cast<uint8_t>(pdu[0] | modbus::kExceptionFlag);
      out[kMbapSize + 1] = static_cast<uint8_t>(Exception::kServerDeviceFailure);
      exc = Exception::kServerDeviceFailure;
      reason = fmt::format("internal error: {}", e.what());
      n = 2;
    }
  }
  if (exc != Exception::kNone) {
    ++exceptions_;
    Event("rejected", fmt::format("{}: FC 0x{:02X}: exception {:02X}: {}", peer, pdu[0],
                                  static_cast<int>(exc), reason));
  }
  WriteMbap(h.transaction_id, h.unit_id, n, out);
  return kMbapSize + n;
}

void Gateway::Impl::OnWrite(const std::vector<int>& entries) {
  bool step = false;
  for (int e : entries) {
    if (e == valve_entry_) {
      cmd_.valve_cmd = std::clamp(image_.GetSi(e), -1.0, 1.0);
    } else if (e == target_entry_) {
      cmd_.target_depth_m = image_.GetSi(e);
    } else if (e == speed_entry_) {
      cmd_.lowering_speed_mps = image_.GetSi(e);
    } else if (e == heartbeat_entry_) {
      const double hb = image_.GetSi(e);
      if (hb != last_heartbeat_) {
        last_heartbeat_ = hb;
        last_heartbeat_step_ = steps_;
        if (safe_ && opt_.clock == ClockMode::kRealtime) {
          safe_ = false;
          Event("safety", "PLC heartbeat back: leaving safe state");
        }
      }
    } else if (e == echo_entry_) {
      const double echo = image_.GetSi(e);
      if (echo != last_echo_) {
        last_echo_ = echo;
        const double lat_ms = (static_cast<double>(steps_) - echo) * plant_->dt_s() * 1e3;
        std::lock_guard lock(latency_mutex_);
        if (static_cast<long>(latency_ms_.size()) < kMaxLatencySamples) {
          latency_ms_.push_back(lat_ms);
        }
      }
    } else if (e == step_entry_) {
      step = true;
    }
  }
  if (step && opt_.clock == ClockMode::kLockstep && running_) {
    for (long i = 0; i < quantum_steps_ && running_ && !plant_done_; ++i) StepOnce();
  }
}

void Gateway::Impl::StepOnce() {
  cmd_.safe_state = safe_;
  plant_->Step(cmd_);
  const long n = ++steps_;
  frame_ = plant_->Sample();
  sim_time_s_ = sim::At(frame_, Signal::kSimTime);
  sim_time_atomic_ = sim_time_s_;
  sim::At(frame_, Signal::kSampleId) = static_cast<double>(n);
  auto status = StatusBits(sim::At(frame_, Signal::kPlantStatus));
  status |= sim::kStatusRunning;
  if (safe_) status |= sim::kStatusSafeState;
  sim::At(frame_, Signal::kPlantStatus) = status;
  sim::At(frame_, Signal::kPlcHeartbeat) = EntrySi(heartbeat_entry_);
  sim::At(frame_, Signal::kSampleIdEcho) = EntrySi(echo_entry_);
  sim::At(frame_, Signal::kStepRequest) = EntrySi(step_entry_);
  sim::At(frame_, Signal::kAhcMode) = EntrySi(mode_entry_);
  image_.Publish(frame_);

  // KPIs and recording.
  const double t = sim_time_s_;
  if (t >= opt_.evaluation_start_s) {
    summary_.depth_error_m.Add(sim::At(frame_, Signal::kManifoldDepth) -
                               sim::At(frame_, Signal::kReferenceDepth));
    summary_.velocity_error_mps.Add(sim::At(frame_, Signal::kManifoldVelocity) -
                                    sim::At(frame_, Signal::kLoweringSpeed));
  }
  if (csv_ && n % record_every_steps_ == 0) {
    sim::LogRow row;
    row.signals = frame_;
    row.wave_elevation_m = sim::At(frame_, Signal::kWaveElevation);
    row.target_depth_m = sim::At(frame_, Signal::kReferenceDepth);
    csv_->Write(row);
  }

  // Heartbeat watchdog (realtime only: in lockstep time stands still between PLC requests).
  if (opt_.clock == ClockMode::kRealtime && heartbeat_timeout_steps_ > 0 && !safe_ &&
      n - last_heartbeat_step_ > heartbeat_timeout_steps_) {
    safe_ = true;
    ++safety_events_;
    Event("safety",
          fmt::format("plc_heartbeat unchanged for {:.3f} s (> {} s): safe state",
                      (n - last_heartbeat_step_) * plant_->dt_s(), opt_.heartbeat_timeout_s));
  }
  if (duration_steps_ > 0 && n >= duration_steps_ && !plant_done_) {
    // Stop stepping now; let replies in flight (the last step_request) reach their clients.
    plant_done_ = true;
    tick_.cancel();
    linger_.expires_after(std::chrono::milliseconds(100));
    linger_.async_wait([this](boost::system::error_code ec) {
      if (!ec) Shutdown("duration reached");
    });
  }
}

void Gateway::Impl::ArmTick() {
  if (!running_ || plant_done_) return;
  tick_.expires_at(next_deadline_);
  tick_.async_wait([this](boost::system::error_code ec) {
    if (ec || !running_) return;
    try {
      OnTick();
    } catch (const std::exception& e) {
      Event("error", fmt::format("plant step: {}", e.what()));
      Shutdown("plant error");
    }
  });
}

void Gateway::Impl::OnTick() {
  const auto now = Clock::now();
  int burst = 0;
  while (running_ && !plant_done_ && next_deadline_ <= now && burst < kMaxCatchUpBurst) {
    const auto lateness = now - next_deadline_;
    if (lateness > dt_) {
      ++late_steps_;
      max_lateness_ms_ = std::max(max_lateness_ms_, lateness.count() * 1e-6);
    }
    StepOnce();
    next_deadline_ += dt_;
    ++burst;
  }
  // Late steps are summarised in the events log at most once per second of plant time.
  if (steps_ % std::max(1L, std::lround(1.0 / plant_->dt_s())) == 0 &&
      late_steps_ > late_reported_) {
    Event("late", fmt::format("{} late steps in the last second ({} in total), worst {:.2f} ms",
                              late_steps_ - late_reported_, late_steps_.load(), max_lateness_ms_));
    late_reported_ = late_steps_;
    max_lateness_ms_ = 0.0;
  }
  ArmTick();
}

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

void Gateway::Impl::Shutdown(const std::string& why) {
  if (!running_) return;
  running_ = false;
  stop_reason_ = why;
  boost::system::error_code ec;
  acceptor_.close(ec);
  tick_.cancel();
  linger_.cancel();
  sweep_.cancel();
  accept_retry_.cancel();
  push_.cancel();
  if (web_) web_->Stop();
  if (signals_) signals_->cancel(ec);
  auto sessions = sessions_;  // Close() edits the list
  for (auto& s : sessions) s->Close("gateway stopping", false);
  io_.stop();
}

void Gateway::Impl::Finish() {
  if (finished_) return;
  finished_ = true;
  run_end_ns_ = Clock::now().time_since_epoch().count();
  if (late_steps_ > late_reported_) {
    Event("late", fmt::format("{} late steps ({} in total)", late_steps_ - late_reported_,
                              late_steps_.load()));
  }
  Event("stop", stop_reason_.empty() ? "event loop ended" : stop_reason_);
  if (csv_) csv_->Close();
  if (!opt_.out_dir.empty()) {
    const GatewayStats s = Stats();
    summary_.duration_s = s.sim_time_s;
    summary_.extra["steps"] = s.steps;
    summary_.extra["wall_time_s"] = s.wall_time_s;
    summary_.extra["late_steps"] = s.late_steps;
    summary_.extra["requests"] = s.requests;
    summary_.extra["exceptions"] = s.exceptions;
    summary_.extra["connections"] = s.connections;
    summary_.extra["refused_connections"] = s.refused_connections;
    summary_.extra["dropped_connections"] = s.dropped_connections;
    summary_.extra["safety_events"] = s.safety_events;
    summary_.extra["plant_warnings"] = plant_->warnings();
    summary_.extra["loop_latency_samples"] = s.loop_latency.samples;
    summary_.extra["loop_latency_p50_ms"] = s.loop_latency.p50_ms;
    summary_.extra["loop_latency_p99_ms"] = s.loop_latency.p99_ms;
    summary_.extra["loop_latency_max_ms"] = s.loop_latency.max_ms;
    try {
      sim::WriteSummaryJson(opt_.out_dir, summary_);
    } catch (const std::exception& e) {
      Event("error", fmt::format("summary.json: {}", e.what()));
    }
  }
  events_.Close();
}

GatewayStats Gateway::Impl::Stats() const {
  GatewayStats s;
  s.steps = steps_;
  s.sim_time_s = sim_time_atomic_;
  const int64_t start = run_start_ns_, end = run_end_ns_;
  if (start != 0) {
    const int64_t stop = end != 0 ? end : Clock::now().time_since_epoch().count();
    s.wall_time_s = (stop - start) * 1e-9;
  }
  s.late_steps = late_steps_;
  s.requests = requests_;
  s.exceptions = exceptions_;
  s.connections = connections_;
  s.refused_connections = refused_;
  s.dropped_connections = dropped_;
  s.active_clients = active_;
  s.safety_events = safety_events_;
  s.safe_state = safe_;
  s.web_clients = web_clients_;
  s.web_pushes = web_pushes_;
  if (web_) {
    s.web_frames_sent = web_->frames_sent();
    s.web_frames_dropped = web_->frames_dropped();
  }
  std::vector<double> lat;
  {
    std::lock_guard lock(latency_mutex_);
    lat = latency_ms_;
  }
  s.loop_latency.samples = static_cast<long>(lat.size());
  if (!lat.empty()) {
    std::sort(lat.begin(), lat.end());
    auto pct = [&](double p) {
      const size_t i = static_cast<size_t>(std::ceil(p * lat.size())) - 1;
      return lat[std::min(i, lat.size() - 1)];
    };
    s.loop_latency.p50_ms = pct(0.50);
    s.loop_latency.p99_ms = pct(0.99);
    s.loop_latency.max_ms = lat.back();
  }
  return s;
}

Gateway::Gateway(GatewayOptions options, std::unique_ptr<sim::PlantInterface> plant)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(plant))) {
  port_ = impl_->port();
  http_port_ = impl_->http_port();
}

Gateway::~Gateway() = default;
void Gateway::Run() { impl_->Run(); }
void Gateway::Stop() { impl_->Stop(); }
GatewayStats Gateway::stats() const { return impl_->Stats(); }

}  // namespace hils::gateway
