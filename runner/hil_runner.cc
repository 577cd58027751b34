#include "runner/hil_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "gateway/gateway.h"
#include "gateway/register_image.h"
#include "modbus/registers.h"
#include "plc_emulator/runtime/softplc.h"
#include "sim/control/law_start_values.h"
#include "sim/offline_run.h"
#include "sim/plant.h"

namespace hils::runner {
namespace {

namespace fs = std::filesystem;

constexpr double kSoftplcTimeoutS = 1.0;  // the soft-PLC's Modbus response timeout in hils run

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Operator write of the AHC mode register (an HMI would do this), before the PLC starts.
void WriteMode(const config::RegisterMap& map, int port, int mode) {
  const auto& entries = map.entries;
  const auto it = std::find_if(entries.begin(), entries.end(), [](const config::RegisterEntry& e) {
    return e.signal == "ahc_mode" && e.access == config::Access::kRW;
  });
  if (it == entries.end()) throw std::runtime_error(map.file + ": no writable ahc_mode entry");
  plc::ModbusTcpOptions o;
  o.port = port;
  plc::ModbusTcpTransport io(o);
  uint16_t regs[4];
  modbus::EncodeValue(it->Format(), mode, regs);
  if (!io.Connect() || io.WriteRegisters(it->address, it->Width(), regs) != plc::IoStatus::kOk) {
    throw std::runtime_error("writing ahc_mode: " + io.last_error());
  }
}

std::string ValueText(const plc::Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) {
          return x ? "TRUE" : "FALSE";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return x;
        } else if constexpr (std::is_same_v<T, double>) {
          return fmt::format("{:.9g}", x);
        } else {
          return std::to_string(x);
        }
      },
      v);
}

CaseResult RunSoftplc(const sim::Scenario& sc, const HilOptions& a) {
  const std::optional<int> mode = AhcModeValue(a.mode);
  if (!mode)
    throw std::invalid_argument(fmt::format("mode: \"{}\" is not one of: ahc, paper, off", a.mode));
  const double duration = a.duration_s.value_or(sc.duration_s);
  const double cycle_s = a.cycle_ms * 1e-3;
  const bool s7 = a.controller == Controller::kS7;
  std::vector<std::string> sources = a.sources;
  if (s7 && sources.empty()) sources = {ProjectPath("iec_programs/s7")};
  std::string program = a.program.empty() ? ProjectPath("iec_programs/ahc_main.st") : a.program;
  if (s7) {
    program.clear();
    for (const std::string& f : sources) program += (program.empty() ? "" : " ") + f;
  }
  const std::string instance = LawInstance(a.controller);
  const std::vector<std::string> start_values = PlcStartValues(sc, a);
  const std::string io = a.io.empty() ? ProjectPath("config/softplc/ahc_io.yaml") : a.io;
  const std::string map = a.map.empty() ? ProjectPath("config/register_map.yaml") : a.map;

  gateway::GatewayOptions go;
  go.map = gateway::LoadGatewayMap(map);
  go.listen_address = "127.0.0.1";
  go.port = 0;
  go.clock = gateway::ClockMode::kLockstep;
  go.quantum_s = cycle_s;
  go.duration_s = duration;
  go.out_dir = a.out_dir;
  go.record_every_s = sc.log_interval_s;
  go.evaluation_start_s = sc.evaluation_start_s;
  go.heartbeat_timeout_s = 0;  // realtime-only watchdog
  go.faults = sc.faults;
  if (!s7) {
    // The binding runtime reads its inputs before it writes step_request: a read never answered
    // stops the lockstep plant, so the fault never ends (the S7 program's MB_CLIENT jobs time
    // out on the PLC clock and its runtime steps on a connection of its own).
    for (const sim::Fault& f : sc.faults) {
      if (f.kind == sim::FaultKind::kLinkSilence ||
          (f.kind == sim::FaultKind::kLinkDelay && f.value >= 1000.0 * kSoftplcTimeoutS)) {
        throw std::invalid_argument(fmt::format(
            "{}:{}: faults: {} stalls a lockstep run with --controller softplc (its reads block "
            "before step_request, {} s timeout): use --controller s7, or hils gateway (realtime) "
            "with hils softplc",
            sc.file, f.line, sim::DescribeFault(f), kSoftplcTimeoutS));
      }
    }
  }
  go.http_listen = a.http;
  go.http_control = a.http_control;
  if (!a.web_root.empty()) go.web_root = a.web_root;
  go.metadata = {{"scenario", sc.name},
                 {"scenario_file", sc.file},
                 {"seed", std::to_string(sc.seed)},
                 {"controller", ControllerName(a.controller)},
                 {"ahc_mode", a.mode},
                 {"plc_cycle_ms", fmt::format("{}", a.cycle_ms)},
                 {"program", program},
                 {"plc_start_values", std::to_string(start_values.size())}};
  for (const auto& kv : sim::InstrumentMetadata(sc)) go.metadata.push_back(kv);
  if (a.log) {
    // The gateway's events as on `hils gateway`'s console: the events.log lines.
    go.on_event = [log = a.log](const gateway::EventRecord& e) {
      if (gateway::ShowOnConsole(e.kind, gateway::EventVerbosity::kNormal))
        log(std::string(e.line));
    };
  }
  gateway::Gateway gw(go, sim::MakePlant(sc));
  if (!a.http.empty() && a.on_http) a.on_http(gw.http_port());

  plc::SoftplcConfig cfg;
  if (s7) {
    cfg.sources = sources;
    cfg.remote = fmt::format("127.0.0.1:{}", gw.port());
    cfg.library_files = {ProjectPath("iec_programs/cont_c.st")};
  } else {
    cfg.program_files = {program};
  }
  cfg.io_file = io;
  cfg.map_file = map;
  cfg.modbus.port = gw.port();
  cfg.modbus.response_timeout_s = kSoftplcTimeoutS;
  cfg.runtime.cycle_s = cycle_s;
  cfg.runtime.lockstep = true;
  cfg.runtime.pace = a.pace;
  cfg.runtime.fused_lockstep = a.fused_lockstep;
  cfg.runtime.max_cycles = std::lround(duration / cycle_s);
  cfg.runtime.reconnect_min_s = 0.01;
  cfg.runtime.reconnect_max_s = 0.1;
  cfg.start_values = start_values;
  std::optional<plc::Softplc> built;
  try {
    built.emplace(cfg, [&](const std::string& s) {
      if (a.log) a.log(s);
    });
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format(
        "{}: the controller: parameters are start values of the program's AHC_CONTROL instance "
        "{}: {}",
        sc.file, instance, e.what()));
  }
  plc::Softplc& plc = *built;
  std::vector<std::optional<plc::Value>> set;  // the start values as the program holds them
  for (const plc::StartValue& v : plc.program().start_values())
    set.push_back(plc.program().instance().Get(v.path));
  if (a.log) {
    a.log(fmt::format("softplc: {} start values from {} controller: into {}", start_values.size(),
                      sc.file, instance));
  }

  std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread gt([&] {
    gw.Run();  // returns at duration_s of plant time (or Stop())
    stop = true;
  });
  // The caller's stop (Ctrl-C) ends the gateway's loop, which ends the soft-PLC's.
  std::thread watch;
  if (a.stop) {
    watch = std::thread([&] {
      while (!stop && !*a.stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (*a.stop) gw.Stop();
    });
  }
  const auto join = [&] {
    gw.Stop();
    gt.join();
    if (watch.joinable()) watch.join();
  };
  CaseResult r;
  try {
    WriteMode(go.map, gw.port(), *mode);
    r.plc = plc.Run(stop);
  } catch (...) {
    join();
    throw;
  }
  join();
  r.wall_s = Seconds(t0);
  if (a.log) {
    // A start value the program overwrote: an input its call wires (the S7 program's lead).
    const auto& values = plc.program().start_values();
    for (size_t i = 0; i < values.size(); ++i) {
      const auto now = plc.program().instance().Get(values[i].path);
      if (now && set[i] && *now != *set[i]) {
        a.log(
            fmt::format("softplc: warning: start value {} did not hold: the program set it to "
                        "{} (an input its call passes?)",
                        values[i].text, ValueText(*now)));
      }
    }
  }
  r.name = sc.name;
  r.controller = a.controller;
  r.mode = a.mode;
  r.out_dir = a.out_dir;
  r.summary = gw.summary();
  if (a.stop && *a.stop) r.summary.metadata["interrupted"] = "true";
  if (!a.out_dir.empty()) {
    std::ofstream(a.out_dir + "/softplc.json") << r.plc->ToJson() << "\n";
    // The program's variables at the end, as `--state-json`: the law's parameters in effect,
    // and the S7 program's DBs (its supervision in "AHC_Status").
    std::ofstream(a.out_dir + "/plc_state.json") << plc.program().instance().ToJson() << "\n";
  }
  return r;
}

CaseResult RunOfflineCase(const sim::Scenario& sc, Controller c, std::optional<double> duration_s,
                          const std::string& out_dir, const std::atomic<bool>* stop = nullptr) {
  sim::OfflineRunOptions o;
  o.controller = ControllerName(c);
  o.duration_s = duration_s;
  o.out_dir = out_dir;
  o.stop = stop;
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.summary = sim::RunOffline(sc, o);
  r.wall_s = Seconds(t0);
  r.name = sc.name;
  r.controller = c;
  r.out_dir = out_dir;
  return r;
}

}  // namespace

std::optional<Controller> ControllerFromName(const std::string& name) {
  if (name == "softplc") return Controller::kSoftplc;
  if (name == "s7") return Controller::kS7;
  if (name == "reference") return Controller::kReference;
  if (name == "none") return Controller::kNone;
  return std::nullopt;
}

std::string ControllerName(Controller c) {
  switch (c) {
    case Controller::kSoftplc:
      return "softplc";
    case Controller::kS7:
      return "s7";
    case Controller::kReference:
      return "reference";
    case Controller::kNone:
      return "none";
  }
  return "?";
}

std::optional<int> AhcModeValue(const std::string& mode) {
  if (mode == "ahc") return 0;
  if (mode == "paper") return 1;
  if (mode == "off") return 2;
  return std::nullopt;
}

sim::KpiFigures CaseResult::figures() const {
  sim::KpiFigures k = sim::FiguresOf(summary);
  k.name = name;
  k.controller = plc ? ControllerName(controller) + ", mode " + mode : ControllerName(controller);
  return k;
}

CaseResult RunCase(const sim::Scenario& sc, const HilOptions& options) {
  if (options.controller == Controller::kSoftplc || options.controller == Controller::kS7) {
    return RunSoftplc(sc, options);
  }
  return RunOfflineCase(sc, options.controller, options.duration_s, options.out_dir, options.stop);
}

CaseResult RunUncontrolled(const sim::Scenario& sc, std::optional<double> duration_s,
                           const std::string& out_dir) {
  return RunOfflineCase(sc, Controller::kNone, duration_s, out_dir);
}

std::string LawInstance(Controller c) {
  return c == Controller::kS7 ? "\"AHC_Control_DB\"" : "ctl";
}

std::vector<std::string> PlcStartValues(const sim::Scenario& sc, const HilOptions& options) {
  sim::control::AhcLawParams law = sc.controller.law;
  law.cycle_ms = static_cast<int32_t>(std::lround(options.cycle_ms));
  const std::string instance = LawInstance(options.controller);
  std::vector<std::string> out = sim::control::LawStartValues(law, instance);
  if (std::abs(options.cycle_ms - law.cycle_ms) > 1e-9) {  // not whole ms: the cycle in us
    const std::string key = instance + ".cycle=";
    for (std::string& v : out) {
      if (v.rfind(key, 0) == 0) {
        v = fmt::format("{}T#{}US", key, std::llround(options.cycle_ms * 1e3));
      }
    }
  }
  return out;
}

std::string ProjectPath(const std::string& path) {
  if (fs::exists(path) || fs::path(path).is_absolute()) return path;
  const std::string in_tree = std::string(HILS_SOURCE_DIR) + "/" + path;
  return fs::exists(in_tree) ? in_tree : path;  // neither: the path as given, for the message
}

}  // namespace hils::runner
