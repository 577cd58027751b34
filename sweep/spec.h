// A sweep spec (`hils sweep SPEC`, docs/sweep.md): a base scenario, a controller and a duration,
// a full grid of scenario keys to vary (with a seed list), and the criteria of "operable".
//
//   base: config/scenarios/case_1-4.yaml   # the spec's folder, else the working directory,
//   controller: softplc                    #   else the source tree
//   duration_s: 600
//   set: {evaluation.start_s: 100}         # optional: fixed overrides
//   vary:                                  # any scenario key; file order, the last fastest
//     sea.hs_m: [0.5, 1.0]
//     seed: [1, 2, 3]
//   criteria: {depth_error_peak_m: 0.10, rope_slack: false, tension_max_kN: 3000}
//
// A case is the base scenario with the spec's overrides (duration_s, set:, one value per vary
// key, and its name) merged on as a `base:` overlay would be (config::Node::
// LoadFileWithOverrides): an unknown or out-of-range key is refused by the scenario loader, as
// in a scenario file, at the spec's file:line.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sim/scenario.h"

namespace hils::sweep {

/// One value of a vary list or set:, as written.
struct SpecValue {
  YAML::Node yaml;   ///< the node as written (a scalar, or a list for a list-valued key)
  std::string text;  ///< its YAML text, e.g. "1.0" or "[1, 2]" (what a case is given, parsed)
  std::string json;  ///< its JSON rendering: a number, true/false, a string or an array
  int line = 0;      ///< line in the spec
};

/// A varied key and its values (at least one).
struct VaryKey {
  std::string key;  ///< scenario key, dotted: "sea.hs_m", "seed"
  int line = 0;
  std::vector<SpecValue> values;
};

/// What "operable" means; an absent criterion is not checked. Every bound is on the evaluation
/// window's KPI (sim/results/kpi.h), and a KPI that was not evaluated (NaN) fails its bound.
struct Criteria {
  std::optional<double> depth_error_peak_m;       ///< depth_error_peak_m <= this
  std::optional<double> velocity_error_peak_mps;  ///< velocity_error_peak_mps <= this
  std::optional<double> tension_max_kN;           ///< rope_tension_peak_kN <= this
  std::optional<bool> rope_slack;                 ///< false: rope_slack_events == 0; true: any
};

/// The criterion keys, in the order the report lists them.
const std::vector<std::string>& CriterionKeys();

struct SweepSpec {
  std::string file;        ///< the spec, absolute
  std::string written;     ///< the spec's path as given (what its errors name)
  std::string base;        ///< the base scenario, absolute
  std::string controller;  ///< softplc | reference | none | s7
  double duration_s = 0.0;
  int duration_line = 0;
  std::vector<std::pair<std::string, SpecValue>> set;  ///< fixed overrides, file order
  std::vector<VaryKey> vary;                           ///< file order
  Criteria criteria;
};

/// Reads and checks a spec; throws config::ConfigError "file:line: key: message". Checks the
/// spec's own keys; the scenario keys are checked when a case is loaded (ExpandAndCheck).
SweepSpec LoadSweepSpec(const std::string& path);

/// One case of the grid: index = its place in the grid (row-major over `vary` in file order, the
/// last key fastest), id = the index zero-padded (CaseId), choice[k] = the value of vary[k].
struct SweepCase {
  size_t index = 0;
  std::string id;
  std::vector<size_t> choice;
};

/// The index zero-padded to max(4, digits of count - 1): "0007".
std::string CaseId(size_t index, size_t count);

/// The full grid, in index order.
std::vector<SweepCase> ExpandGrid(const SweepSpec& spec);

/// The scenario of one case (name "<spec stem>_<id>"); `text` as sim::LoadScenario gives it.
/// Throws config::ConfigError at the spec's file:line for a key or value the loader refuses.
sim::Scenario CaseScenario(const SweepSpec& spec, const SweepCase& c,
                           sim::ScenarioText* text = nullptr);

/// The grid, each case's scenario loaded once (so a bad key or value is refused before anything
/// runs). Throws the first case's error.
std::vector<SweepCase> ExpandAndCheck(const SweepSpec& spec);

}  // namespace hils::sweep
