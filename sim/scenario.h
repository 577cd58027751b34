// A scenario: everything needed to reproduce one run (seed, step, duration and every model).
//
// Loaded from config/scenarios/*.yaml by one loader that knows every key: unknown keys, missing
// values, non-numbers and out-of-range values fail with "file:line: key: message" before anything
// runs or is written. Each section is read by its module's own loader (sea, vessel, crane, rope,
// manifold, winch, sensors, controller); the top level is read here.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "config/loader/config_node.h"

#include "sim/control/ahc_controller.h"
#include "sim/crane/crane.h"
#include "sim/environment.h"
#include "sim/faults/faults.h"
#include "sim/hydro/vessel_hydro.h"
#include "sim/manifold/manifold.h"
#include "sim/rope/rope.h"
#include "sim/sensors/sensors.h"
#include "sim/waves/sea.h"
#include "sim/winch/winch.h"

namespace hils::sim {

/// What the operator asks for (the `operation:` section).
struct OperationParams {
  double target_depth_m = 197.1;    // depth-hold set-point, m below still water
  double lowering_speed_mps = 0.0;  // constant lowering speed (cases 2-x), positive down
};

struct Scenario {
  std::string name;  // e.g. "case_1-3"
  std::string file;  // path it was loaded from
  std::string description;
  uint64_t seed = 0;
  double step_s = 0.001;  // plant step
  double duration_s = 600.0;
  double log_interval_s = 0.01;       // timeseries.csv row interval
  double evaluation_start_s = 100.0;  // KPIs are taken over t >= this (after transients)
  Environment environment;            // g and rho, copied into every model below
  waves::SeaParams sea;
  hydro::VesselConfig vessel;
  crane::CraneParams crane;
  rope::RopeParams rope;
  manifold::ManifoldParams manifold;
  winch::WinchParams winch;
  SensorParams sensors;
  OperationParams operation;
  control::AhcControllerParams controller;
  std::vector<Fault> faults;  // scripted faults (`faults:`, sim/faults/faults.h); none by default
  /// Every value a reader took from a code default because the file (and its bases) did not
  /// state it; the shipped case files state everything (tests/sim/plant/scenario_test.cc).
  std::vector<config::Fallback> code_defaults;
};

/// A scenario file as text: the files it is made of and two YAML renderings.
struct ScenarioText {
  std::vector<std::string> files;  ///< the file, then its `base:` chain
  std::string merged;              ///< the file merged onto its bases, as written
  std::string resolved;            ///< every value the readers used, code defaults included
};

/// Loads and validates a scenario file and its `base:` chain (config/loader/config_node.h);
/// throws config::ConfigError ("file:line: key: message"). With `text`, also renders it.
Scenario LoadScenario(const std::string& path, ScenarioText* text = nullptr);
/// The same from a document already loaded (config::Node::LoadFileWithOverrides: `hils sweep`'s
/// cases); `file` is what Scenario::file and the run's metadata name.
Scenario LoadScenario(const config::Node& root, const std::string& file,
                      ScenarioText* text = nullptr);
/// The same from YAML text; `name` stands for the file in errors and the default name, and a
/// `base:` is taken relative to its folder (tests, fuzz/scenario_fuzz.cc).
Scenario LoadScenarioString(const std::string& yaml, const std::string& name,
                            ScenarioText* text = nullptr);

/// What a run's metadata says about its instruments: "instruments" = "ideal", or "modelled on N
/// channels" (noise, delay, sampling, bias, drift or dropouts on N measured signals; the MRU
/// high-pass alone does not count), and "depth_source" = the PLC law's measured | estimated.
std::map<std::string, std::string> InstrumentMetadata(const Scenario& scenario);

}  // namespace hils::sim
