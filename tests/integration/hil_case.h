// Test helper: one scenario through the full HIL loop in lockstep (gateway thread on an ephemeral
// loopback port + the soft-PLC running iec_programs/ahc_main.st over Modbus/TCP), the same
// composition `hils run` uses, with its KPIs read back from the gateway's summary.json.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "gateway/gateway.h"
#include "gateway/register_image.h"
#include "modbus/registers.h"
#include "plc_emulator/runtime/softplc.h"
#include "sim/offline_run.h"
#include "sim/plant.h"
#include "sim/scenario.h"

namespace hils::testing {

struct HilKpis {
  double depth_peak_m = NAN, depth_rms_m = NAN, velocity_peak_mps = NAN, velocity_rms_mps = NAN;
  plc::RuntimeReport plc;
  double wall_s = 0;
};

inline std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline double JsonNumber(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return NAN;
  return std::strtod(text.c_str() + at + key.size() + 3, nullptr);
}

/// gtest parameter name of a case parameter with a `name` member: "case_1-3" -> "case_1_3".
struct CaseParamName {
  template <class P>
  std::string operator()(const ::testing::TestParamInfo<P>& info) const {
    std::string n = info.param.name;
    for (char& ch : n) {
      if (ch == '-') ch = '_';
    }
    return n;
  }
};

/// A fresh temporary folder for one run's results.
inline std::string TempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("hils_integration_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

/// Runs `sc` (its duration_s and evaluation_start_s as given) with ahc_mode `mode`
/// (0 ahc, 1 paper, 2 off) at a 10 ms PLC cycle; writes results into out_dir.
inline HilKpis RunHil(const sim::Scenario& sc, int mode, const std::string& out_dir) {
  const std::string root = HILS_SOURCE_DIR;
  gateway::GatewayOptions go;
  go.map = gateway::LoadGatewayMap(root + "/config/register_map.yaml");
  go.port = 0;
  go.clock = gateway::ClockMode::kLockstep;
  go.quantum_s = 0.010;
  go.duration_s = sc.duration_s;
  go.out_dir = out_dir;
  go.record_every_s = sc.log_interval_s;
  go.evaluation_start_s = sc.evaluation_start_s;
  go.heartbeat_timeout_s = 0;
  go.metadata = {{"scenario", sc.name}, {"controller", "softplc"}};
  gateway::Gateway gw(go, sim::MakePlant(sc));

  plc::SoftplcConfig cfg;
  cfg.program_files = {root + "/iec_programs/ahc_main.st"};
  cfg.io_file = root + "/config/softplc/ahc_io.yaml";
  cfg.map_file = root + "/config/register_map.yaml";
  cfg.modbus.port = gw.port();
  cfg.runtime.lockstep = true;
  cfg.runtime.max_cycles = std::lround(sc.duration_s / 0.010);
  plc::Softplc softplc(cfg, [](const std::string&) {});

  std::atomic<bool> stop{false};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread gt([&] {
    gw.Run();
    stop = true;
  });
  try {
    // Operator: AHC mode into its holding register before the first scan.
    const auto& specs = go.map.entries;
    for (const auto& s : specs) {
      if (s.signal == "ahc_mode" && s.access == config::Access::kRW) {
        plc::ModbusTcpOptions o;
        o.port = gw.port();
        plc::ModbusTcpTransport op(o);
        uint16_t r[4];
        modbus::EncodeValue(s.Format(), mode, r);
        if (!op.Connect() || op.WriteRegisters(s.address, s.Width(), r) != plc::IoStatus::kOk) {
          throw std::runtime_error("ahc_mode write failed: " + op.last_error());
        }
      }
    }
  } catch (...) {
    gw.Stop();
    gt.join();
    throw;
  }
  HilKpis k;
  k.plc = softplc.Run(stop);
  gw.Stop();
  gt.join();
  k.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string j = Slurp(out_dir + "/summary.json");
  k.depth_peak_m = JsonNumber(j, "depth_error_peak_m");
  k.depth_rms_m = JsonNumber(j, "depth_error_rms_m");
  k.velocity_peak_mps = JsonNumber(j, "velocity_error_peak_mps");
  k.velocity_rms_mps = JsonNumber(j, "velocity_error_rms_mps");
  return k;
}

/// The same case uncontrolled (the lead's offline plant, controller none), same window.
inline sim::RunSummary RunUncontrolled(const sim::Scenario& sc) {
  sim::OfflineRunOptions o;
  o.controller = "none";
  return sim::RunOffline(sc, o);
}

inline sim::Scenario LoadCase(const std::string& name, double duration_s, double eval_start_s) {
  sim::Scenario sc =
      sim::LoadScenario(std::string(HILS_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
  sc.duration_s = duration_s;
  sc.evaluation_start_s = eval_start_s;
  return sc;
}

}  // namespace hils::testing
