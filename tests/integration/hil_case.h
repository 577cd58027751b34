// Test helper: one scenario through the full HIL loop in lockstep, by the runner `hils run` uses
// (runner/hil_runner.h): gateway thread on an ephemeral loopback port + the soft-PLC running
// iec_programs/ahc_main.st over Modbus/TCP. KPIs come from the run's summary struct.
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "runner/hil_runner.h"
#include "sim/results/recorder.h"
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
  runner::HilOptions o;
  o.controller = runner::Controller::kSoftplc;
  o.mode = mode == 1 ? "paper" : mode == 2 ? "off" : "ahc";
  o.out_dir = out_dir;
  const runner::CaseResult r = runner::RunCase(sc, o);
  HilKpis k;
  k.plc = *r.plc;
  k.wall_s = r.wall_s;
  k.depth_peak_m = r.summary.depth_error_m.peak();
  k.depth_rms_m = r.summary.depth_error_m.rms();
  k.velocity_peak_mps = r.summary.velocity_error_mps.peak();
  k.velocity_rms_mps = r.summary.velocity_error_mps.rms();
  return k;
}

/// The same case uncontrolled (the offline plant, controller none), same window.
inline sim::RunSummary RunUncontrolled(const sim::Scenario& sc) {
  return runner::RunUncontrolled(sc, std::nullopt, "").summary;
}

inline sim::Scenario LoadCase(const std::string& name, double duration_s, double eval_start_s) {
  sim::Scenario sc =
      sim::LoadScenario(std::string(HILS_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
  sc.duration_s = duration_s;
  sc.evaluation_start_s = eval_start_s;
  return sc;
}

}  // namespace hils::testing
