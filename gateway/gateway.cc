#include "gateway/gateway_impl.h"

#include <fmt/format.h>

namespace hils::gateway {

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

Gateway::Impl::Impl(GatewayOptions options, std::unique_ptr<sim::PlantInterface> plant)
    : opt_(std::move(options)),
      allow_(opt_.allow),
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
  image_.Publish(frame_);
  sim_time_s_ = sim::At(frame_, Signal::kSimTime);

  events_.AddObserver(opt_.on_event);
  last_mode_ = EntrySi(mode_entry_);

  // A numeric address as given; a host name ("localhost") resolved, its IPv4 address first.
  boost::system::error_code ec;
  asio::ip::address listen_ip = asio::ip::make_address(opt_.listen_address, ec);
  if (ec) {
    tcp::resolver resolver(io_);
    const auto results = resolver.resolve(opt_.listen_address, "", ec);
    if (ec || results.empty()) {
      throw std::runtime_error(fmt::format("listen address \"{}\": {}", opt_.listen_address,
                                           ec ? ec.message() : "no address"));
    }
    listen_ip = results.begin()->endpoint().address();
    for (const auto& r : results) {
      if (r.endpoint().address().is_v4()) {
        listen_ip = r.endpoint().address();
        break;
      }
    }
  }
  const tcp::endpoint ep(listen_ip, opt_.port);
  try {
    acceptor_.open(ep.protocol());
    acceptor_.set_option(tcp::acceptor::reuse_address(true));
    acceptor_.bind(ep);
    acceptor_.listen(asio::socket_base::max_listen_connections);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error(fmt::format("Modbus listener {}:{}: {}", listen_ip.to_string(),
                                         opt_.port, e.code().message()));
  }
  if (!IsLoopback(listen_ip)) {
    listen_warning_ = fmt::format(
        "listening on {}, not loopback: any host that reaches it can {} the plant{}",
        listen_ip.to_string(), opt_.allow.empty() ? "read and write" : "try to reach",
        opt_.allow.empty() ? ", and no --allow restricts who (give --allow ADDRESS[/BITS])"
                           : " (--allow restricts who is served)");
    Event("warning", listen_warning_);
  }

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
    events_.AddObserver([this](const EventRecord& e) { web_events_.Add(e); });
  }

  if (!opt_.out_dir.empty()) {
    auto meta = opt_.metadata;
    meta.emplace_back("source", "hils gateway");
    meta.emplace_back("clock", opt_.clock == ClockMode::kRealtime ? "realtime" : "lockstep");
    meta.emplace_back("step_s", fmt::format("{}", dt));
    csv_ = std::make_unique<sim::TimeseriesWriter>(opt_.out_dir, meta, !opt_.faults.empty());
    events_.Open(opt_.out_dir);
  }
  for (const auto& [k, v] : opt_.metadata) summary_.metadata[k] = v;
  summary_.metadata["clock"] = opt_.clock == ClockMode::kRealtime ? "realtime" : "lockstep";
  summary_.metadata["map"] = opt_.map.file;
  summary_.metadata["listen"] = fmt::format("{}:{}", opt_.listen_address, port());
  summary_.evaluation_start_s = opt_.evaluation_start_s;
  summary_.lowering = cmd_.lowering_speed_mps > 0;
  if (opt_.faults.size() > sim::kMaxFaults) {
    throw std::invalid_argument(fmt::format("gateway: at most {} faults", sim::kMaxFaults));
  }
  for (const sim::Fault& f : opt_.faults) {
    sim::FaultReport r;
    r.kind = sim::FaultKindName(f.kind);
    if (f.signal) r.signal = sim::SignalName(*f.signal);
    r.description = sim::DescribeFault(f);
    r.at_s = f.at_s;
    r.duration_s = f.duration_s;
    r.value = f.value;
    summary_.faults.push_back(r);
  }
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

void Gateway::Impl::OnWrite(const std::vector<int>& entries) {
  bool step = false;
  for (int e : entries) {
    if (e == valve_entry_) {
      cmd_.valve_cmd = std::clamp(image_.GetSi(e), -1.0, 1.0);
      if (writing_peer_ && *writing_peer_ != valve_writer_) {
        valve_writer_ = *writing_peer_;
        Event("write", fmt::format("{}: now writes valve_cmd", valve_writer_));
      }
      if (cmd_.valve_cmd == 0.0 && last_valve_written_ != 0.0) NoteFaultReaction("valve_cmd 0");
      last_valve_written_ = cmd_.valve_cmd;
    } else if (e == target_entry_) {
      OperatorWrite(e, cmd_.target_depth_m);
      cmd_.target_depth_m = image_.GetSi(e);
    } else if (e == speed_entry_) {
      OperatorWrite(e, cmd_.lowering_speed_mps);
      cmd_.lowering_speed_mps = image_.GetSi(e);
    } else if (e == mode_entry_) {
      OperatorWrite(e, last_mode_);
      last_mode_ = image_.GetSi(e);
    } else if (e == heartbeat_entry_) {
      const double hb = image_.GetSi(e);
      if (hb != last_heartbeat_) {
        last_heartbeat_ = hb;
        last_heartbeat_step_ = steps_;
        if (safe_) {  // a watchdog trip (realtime) or a fast trip (either clock)
          safe_ = false;
          ++safety_exits_;
          Event("safety", "PLC heartbeat back: leaving safe state");
        }
      }
    } else if (e == echo_entry_) {
      const double echo = image_.GetSi(e);
      // Only a real echo is a latency sample: an id the plant has stamped, not the 0 a PLC
      // holds in its output before its first real one (7 s of "latency" for a PLC that came
      // 7 s late), nor an id from the future.
      if (echo != last_echo_ && echo > 0 && echo <= static_cast<double>(steps_)) {
        last_echo_ = echo;
        const long lag = std::lround(static_cast<double>(steps_) - echo);
        std::lock_guard lock(latency_mutex_);
        ++latency_steps_[lag];
        ++latency_samples_;
      }
    } else if (e == step_entry_) {
      step = true;
      request_stepped_ = true;
    }
  }
  if (step && opt_.clock == ClockMode::kLockstep && running_) {
    for (long i = 0; i < quantum_steps_ && running_ && !plant_done_; ++i) StepOnce();
  }
}

void Gateway::Impl::OperatorWrite(int entry, double before_si) {
  const double now_si = image_.GetSi(entry);
  if (!writing_peer_ || now_si == before_si) return;  // web writes log web-write themselves
  const config::RegisterEntry& e = image_.map().entries[static_cast<size_t>(entry)];
  const std::string unit = e.unit.empty() ? "" : " " + e.unit;
  Event("write",
        fmt::format("{}: {} = {:g}{} (was {:g}{})", *writing_peer_, e.name,
                    config::SiToEdge(e, now_si), unit, config::SiToEdge(e, before_si), unit));
}

void Gateway::Impl::OnClientGone(const std::string& peer, const std::string& why) {
  if (peer != valve_writer_) return;
  valve_writer_.clear();
  if (!opt_.trip_on_plc_disconnect || !running_ || plant_done_ || safe_) return;
  safe_ = true;
  ++safety_events_;
  Event("safety",
        fmt::format("valve_cmd writer {} disconnected ({}): safe state at once", peer, why));
  NoteFaultReaction("safe state");
}

void Gateway::Impl::StepOnce() {
  cmd_.safe_state = safe_;
  plant_->Step(cmd_);
  const long n = ++steps_;
  frame_ = plant_->Sample();
  // Plant time from the truth: a sensor fault may act on the published sim_time.
  const sim::SignalFrame truth = plant_->Truth();
  sim_time_s_ = sim::At(truth, Signal::kSimTime);
  sim_time_atomic_ = sim_time_s_;
  // One owner per signal (sim/signals.h): sample_id and the plant's status bits, the safe-state
  // bit among them (from the command the plant was stepped with), are the plant's; the gateway
  // adds only its own running bit and the PLC's registers.
  sim::At(frame_, Signal::kPlantStatus) =
      StatusBits(sim::At(frame_, Signal::kPlantStatus)) | sim::kStatusRunning;
  sim::At(frame_, Signal::kPlcHeartbeat) = EntrySi(heartbeat_entry_);
  sim::At(frame_, Signal::kSampleIdEcho) = EntrySi(echo_entry_);
  sim::At(frame_, Signal::kStepRequest) = EntrySi(step_entry_);
  sim::At(frame_, Signal::kAhcMode) = EntrySi(mode_entry_);
  image_.Publish(frame_);
  if (!opt_.faults.empty()) UpdateFaults();

  // KPIs and recording, on the true signals (sim/results/kpi.h): what the PLC saw is in the
  // register image, what happened is here.
  sim::AddKpiSample(&summary_, truth);
  if (csv_ && n % record_every_steps_ == 0) {
    sim::LogRow row;
    row.signals = truth;
    row.wave_elevation_m = sim::At(truth, Signal::kWaveElevation);
    row.target_depth_m = sim::At(truth, Signal::kReferenceDepth);
    row.fault_mask = fault_mask_;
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
    NoteFaultReaction("safe state");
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
  CloseSessions("gateway stopping");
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
  {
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
    summary_.extra["safety_events"] = s.safety_events;  // entries
    summary_.extra["safety_exits"] = s.safety_exits;
    summary_.extra["plant_warnings"] = plant_->warnings();
    summary_.extra["loop_latency_samples"] = s.loop_latency.samples;
    summary_.extra["loop_latency_p50_ms"] = s.loop_latency.p50_ms;
    summary_.extra["loop_latency_p99_ms"] = s.loop_latency.p99_ms;
    summary_.extra["loop_latency_max_ms"] = s.loop_latency.max_ms;
    AddFaultSummary();
  }
  if (!opt_.out_dir.empty()) {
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
  s.safety_exits = safety_exits_;
  s.safe_state = safe_;
  s.web_clients = web_clients_;
  s.web_pushes = web_pushes_;
  if (web_) {
    s.web_frames_sent = web_->frames_sent();
    s.web_frames_dropped = web_->frames_dropped();
  }
  {
    std::lock_guard lock(latency_mutex_);
    const long n = latency_samples_;
    s.loop_latency.samples = n;
    if (n > 0) {
      const double step_ms = plant_->dt_s() * 1e3;
      // The sample of rank ceil(p n) (1-based) in ascending order, as a sorted list gives it.
      auto pct = [&](double p) {
        const long rank = std::max(1L, static_cast<long>(std::ceil(p * static_cast<double>(n))));
        long seen = 0;
        for (const auto& [lag, count] : latency_steps_) {
          seen += count;
          if (seen >= rank) return static_cast<double>(lag) * step_ms;
        }
        return static_cast<double>(latency_steps_.rbegin()->first) * step_ms;
      };
      s.loop_latency.p50_ms = pct(0.50);
      s.loop_latency.p99_ms = pct(0.99);
      s.loop_latency.max_ms = static_cast<double>(latency_steps_.rbegin()->first) * step_ms;
    }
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
sim::RunSummary Gateway::summary() const { return impl_->Summary(); }
GatewayStats Gateway::stats() const { return impl_->Stats(); }
const std::string& Gateway::listen_warning() const { return impl_->listen_warning(); }

}  // namespace hils::gateway
