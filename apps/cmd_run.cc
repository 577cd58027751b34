// hils run: the main job. The gateway (lockstep, in-process thread, ephemeral loopback port) and
// the soft-PLC (thread) connected through real loopback Modbus/TCP; results and the KPI table
// beside the paper's (docs/softplc.md).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "apps/commands.h"
#include "gateway/gateway.h"
#include "gateway/register_image.h"
#include "modbus/registers.h"
#include "plc_emulator/runtime/softplc.h"
#include "sim/offline_run.h"
#include "sim/plant.h"
#include "sim/results/kpi.h"
#include "sim/results/report.h"
#include "sim/scenario.h"

namespace hils::apps {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string scenario, controller = "softplc", mode = "ahc", out, program, io, map;
  double cycle_ms = 10.0, duration_s = -1.0;
  bool all = false, quiet = false;
  std::string http;           // web view of the soft-PLC run, HOST:PORT
  bool http_control = false;  // operator controls in the web view
  double pace = -1.0;         // lockstep pacing, x real time; < 0: 1 with --http, else flat out
};

std::string DefaultPath(const std::string& rel) {
  if (fs::exists(rel)) return rel;
  return std::string(HILS_SOURCE_DIR) + "/" + rel;
}

int ModeValue(const std::string& mode) {
  if (mode == "paper") return 1;
  if (mode == "off") return 2;
  return 0;
}

double JsonNumber(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size() + 3, nullptr);
}

// The figures of summary.json that the table needs (flat numbers written by sim/results).
sim::KpiFigures ReadKpis(const std::string& dir) {
  std::ifstream f(dir + "/summary.json");
  if (!f) throw std::runtime_error(dir + "/summary.json: not written");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  sim::KpiFigures k;
  k.depth_peak_m = JsonNumber(t, "depth_error_peak_m");
  k.depth_rms_m = JsonNumber(t, "depth_error_rms_m");
  k.velocity_peak_mps = JsonNumber(t, "velocity_error_peak_mps");
  k.velocity_rms_mps = JsonNumber(t, "velocity_error_rms_mps");
  k.lowering = t.find("\"lowering\": true") != std::string::npos;
  k.evaluation_start_s = JsonNumber(t, "evaluation_start_s");
  k.duration_s = JsonNumber(t, "duration_s");
  return k;
}

struct CaseRun {
  std::string name, controller, mode, out_dir;
  sim::KpiFigures kpis;
  double wall_s = 0;
  plc::RuntimeReport plc;
  bool plc_ran = false;
};

// Operator write of the AHC mode register (an HMI would do this), before the PLC starts.
void WriteMode(const config::RegisterMap& map, int port, int mode) {
  const auto& specs = map.entries;
  const auto it = std::find_if(specs.begin(), specs.end(), [](const config::RegisterEntry& s) {
    return s.signal == "ahc_mode" && s.access == config::Access::kRW;
  });
  if (it == specs.end()) throw std::runtime_error(map.file + ": no writable ahc_mode entry");
  plc::ModbusTcpOptions o;
  o.port = port;
  plc::ModbusTcpTransport io(o);
  uint16_t regs[4];
  modbus::EncodeValue(it->Format(), mode, regs);
  if (!io.Connect() || io.WriteRegisters(it->address, it->Width(), regs) != plc::IoStatus::kOk) {
    throw std::runtime_error("writing ahc_mode: " + io.last_error());
  }
}

CaseRun RunSoftplcCase(const sim::Scenario& sc, const RunArgs& a, const std::string& mode,
                       const std::string& out_dir) {
  const double duration = a.duration_s > 0 ? a.duration_s : sc.duration_s;
  const double cycle_s = a.cycle_ms * 1e-3;
  gateway::GatewayOptions go;
  go.map = gateway::LoadGatewayMap(a.map);
  go.listen_address = "127.0.0.1";
  go.port = 0;
  go.clock = gateway::ClockMode::kLockstep;
  go.quantum_s = cycle_s;
  go.duration_s = duration;
  go.out_dir = out_dir;
  go.record_every_s = sc.log_interval_s;
  go.evaluation_start_s = sc.evaluation_start_s;
  go.heartbeat_timeout_s = 0;  // realtime-only watchdog
  go.http_listen = a.http;
  go.http_control = a.http_control;
  go.web_root = DefaultWebRoot();
  go.metadata = {{"scenario", sc.name},
                 {"scenario_file", sc.file},
                 {"seed", std::to_string(sc.seed)},
                 {"controller", "softplc"},
                 {"ahc_mode", mode},
                 {"plc_cycle_ms", fmt::format("{}", a.cycle_ms)},
                 {"program", a.program}};
  const int map_mode = ModeValue(mode);
  gateway::Gateway gw(go, sim::MakePlant(sc));
  const int port = gw.port();
  if (!a.http.empty()) {
    std::fprintf(stderr, "hils run: %s web view on http://%s:%u/\n", sc.name.c_str(),
                 gateway::ParseListen(a.http).first.c_str(), gw.http_port());
  }

  plc::SoftplcConfig cfg;
  cfg.program_files = {a.program};
  cfg.io_file = a.io;
  cfg.map_file = a.map;
  cfg.modbus.port = port;
  cfg.runtime.cycle_s = cycle_s;
  cfg.runtime.lockstep = true;
  cfg.runtime.pace = a.pace >= 0 ? a.pace : (a.http.empty() ? 0.0 : 1.0);
  cfg.runtime.max_cycles = std::lround(duration / cycle_s);
  cfg.runtime.reconnect_min_s = 0.01;
  cfg.runtime.reconnect_max_s = 0.1;
  plc::Softplc plc(cfg, [&](const std::string& s) {
    if (!a.quiet) std::fprintf(stderr, "%s\n", s.c_str());
  });

  std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread gt([&] {
    gw.Run();  // returns at duration_s of plant time (or Stop())
    stop = true;
  });
  CaseRun r;
  try {
    WriteMode(go.map, port, map_mode);
    r.plc = plc.Run(stop);
  } catch (...) {
    gw.Stop();
    gt.join();
    throw;
  }
  gw.Stop();
  gt.join();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.plc_ran = true;
  r.name = sc.name;
  r.controller = "softplc";
  r.mode = mode;
  r.out_dir = out_dir;
  std::ofstream(out_dir + "/softplc.json") << r.plc.ToJson() << "\n";
  r.kpis = ReadKpis(out_dir);
  return r;
}

std::string Table(const CaseRun& run, const CaseRun* base) {
  sim::KpiFigures k = run.kpis;
  k.name = run.name;
  k.controller = run.controller == "softplc" ? "softplc, mode " + run.mode : run.controller;
  std::string out = sim::FormatKpiTable(k, base ? &base->kpis : nullptr);
  if (run.plc_ran) {
    const auto& p = run.plc;
    out += fmt::format(
        "  soft-PLC: {} cycles, wall {:.1f} s ({:.1f}x real time), cycle p50/p99 {:.0f}/{:.0f} us, "
        "{} exceptions, {}\n",
        p.cycles, run.wall_s, run.wall_s > 0 ? k.duration_s / run.wall_s : 0.0,
        p.cycle_time.p50_s * 1e6, p.cycle_time.p99_s * 1e6, p.modbus_exceptions,
        p.stopped ? "STOP" : "RUN");
  }
  return out;
}

// softplc: the HIL loop. reference / none: the lead's offline plant with a native controller
// (sim/offline_run.h), no network; `none` is also the uncontrolled baseline of --all.
CaseRun RunCase(const sim::Scenario& sc, const RunArgs& a, const std::string& controller,
                const std::string& mode, const std::string& out_dir) {
  if (controller == "softplc") return RunSoftplcCase(sc, a, mode, out_dir);
  sim::OfflineRunOptions o;
  o.controller = controller;
  if (a.duration_s > 0) o.duration_s = a.duration_s;
  o.out_dir = out_dir;
  const auto t0 = std::chrono::steady_clock::now();
  const sim::RunSummary s = sim::RunOffline(sc, o);
  CaseRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.name = sc.name;
  r.controller = controller;
  r.out_dir = out_dir;
  r.kpis = sim::FiguresOf(s);
  return r;
}

int RunMain(const RunArgs& a0) {
  RunArgs a = a0;
  a.program = a.program.empty() ? DefaultPath("iec_programs/ahc_main.st") : a.program;
  a.io = a.io.empty() ? DefaultPath("config/softplc/ahc_io.yaml") : a.io;
  a.map = a.map.empty() ? DefaultPath("config/register_map.yaml") : a.map;
  std::vector<std::string> files;
  if (a.all) {
    for (const auto& e : fs::directory_iterator(DefaultPath("config/scenarios"))) {
      const std::string n = e.path().filename().string();
      if (n.rfind("case_", 0) == 0 && e.path().extension() == ".yaml") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error("--all: no config/scenarios/case_*.yaml");
  } else {
    files.push_back(a.scenario);
  }
  const std::string out_root = a.out.empty() ? "results/run" : a.out;
  int rc = 0;
  std::vector<std::string> summary;
  for (const auto& f : files) {
    const sim::Scenario sc = sim::LoadScenario(f);
    const std::string dir =
        a.all || a.controller == "softplc" ? out_root + "/" + sc.name : out_root;
    if (a.all) {
      const CaseRun base = RunCase(sc, a, "none", "off", dir + "/none");
      const CaseRun ctrl = RunCase(sc, a, "softplc", a.mode, dir + "/softplc");
      std::printf("%s\n", Table(ctrl, &base).c_str());
      std::fflush(stdout);
      const CaseRun paper = RunCase(sc, a, "softplc", "paper", dir + "/softplc_paper");
      std::printf("%s\n", Table(paper, &base).c_str());
      if (ctrl.plc.stopped || paper.plc.stopped) rc = 1;
      const bool low = base.kpis.lowering;
      const auto peak = [](const CaseRun& r) { return r.kpis.headline_peak(); };
      const auto red = [&](const CaseRun& r) { return sim::ReductionPct(peak(r), peak(base)); };
      const auto pf = sim::PaperFigures(sc.name).reduction_pct;
      summary.push_back(fmt::format(
          "  {:<14} {:<9} {:>12.4f} {:>12.4f} {:>9.2f} {:>12.4f} {:>9.2f} {:>8}", sc.name,
          low ? "velocity" : "heave", peak(base), peak(ctrl), red(ctrl), peak(paper), red(paper),
          pf && !low ? fmt::format("{:.1f}", *pf) : std::string("-")));
    } else {
      const std::string run_dir = a.out.empty() ? dir : a.out;
      const CaseRun run = RunCase(sc, a, a.controller, a.mode, run_dir);
      // The same case uncontrolled (offline, seconds), so the table shows the reduction the paper
      // reports rather than a controlled peak beside an uncontrolled one.
      std::optional<CaseRun> base;
      if (a.controller != "none") base = RunCase(sc, a, "none", "off", run_dir + "/uncontrolled");
      std::printf("%s\n", Table(run, base ? &*base : nullptr).c_str());
      sim::WriteReport(run_dir);  // report.html + figures, beside the results
      if (run.plc.stopped) rc = 1;
    }
    std::fflush(stdout);
  }
  if (a.all) {
    std::printf(
        "Peak-error reductions vs the same case uncontrolled (evaluation window of each case)\n");
    std::printf("  %-14s %-9s %12s %12s %9s %12s %9s %8s\n", "case", "error", "uncontrolled",
                "AHC peak", "AHC %", "paper-mode", "paper-m %", "paper %");
    for (const auto& l : summary) std::printf("%s\n", l.c_str());
    std::printf("  report: %s\n", sim::WriteIndex(out_root).c_str());
  }
  return rc;
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand(
      "run", "Main job: gateway (lockstep) + soft-PLC over loopback Modbus/TCP; results + KPIs");
  auto* sc =
      cmd->add_option("--scenario", args->scenario, "scenario YAML")->check(CLI::ExistingFile);
  auto* all = cmd->add_flag("--all", args->all,
                            "every config/scenarios/case_*.yaml, controlled and uncontrolled");
  sc->excludes(all);
  cmd->add_option("--controller", args->controller, "softplc | reference | none")
      ->check(CLI::IsMember({"softplc", "reference", "none"}));
  cmd->add_option("--mode", args->mode, "AHC mode written to ahc_mode: ahc | paper | off")
      ->check(CLI::IsMember({"ahc", "paper", "off"}));
  cmd->add_option("--cycle-ms", args->cycle_ms, "PLC cycle = lockstep quantum, ms")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--duration", args->duration_s, "plant seconds (default: the scenario's)");
  cmd->add_option("--out", args->out, "results folder (default results/run/<case>)");
  cmd->add_option("--program", args->program, "ST program (default iec_programs/ahc_main.st)");
  cmd->add_option("--io", args->io, "I/O binding (default config/softplc/ahc_io.yaml)");
  cmd->add_option("--map", args->map, "register map (default config/register_map.yaml)");
  cmd->add_flag("--quiet", args->quiet, "no soft-PLC log lines");
  auto* http = cmd->add_option("--http", args->http,
                               "serve the live web view of the soft-PLC run on HOST:PORT");
  http->excludes(all);
  cmd->add_flag("--http-control", args->http_control, "operator controls in the web view")
      ->needs(http);
  cmd->add_option("--pace", args->pace,
                  "run at most this many times real time (default: 1 with --http, else flat out)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    if (!args->all && args->scenario.empty()) throw CLI::RequiredError("--scenario or --all");
    if (!args->http.empty() && args->controller != "softplc") {
      throw CLI::ValidationError("--http", "the web view needs --controller softplc");
    }
    ExitCode() = RunMain(*args);
  });
}

}  // namespace hils::apps
