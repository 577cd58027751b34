// Operability: a case against the criteria, sea states across seeds, and the limiting Hs.
//
// A case meets the criteria when it is done and every stated bound holds on its KPIs (a KPI that
// was not evaluated, NaN, fails). A sea state is every varied value but the seed; it is operable
// when every one of its seeds is done and meets every criterion, not operable when a done seed
// misses one, and unknown while a seed is failed or not run (and none misses). The limiting Hs
// of a Tp (and heading, ...) is the highest Hs of the grid such that it and every lower Hs are
// operable.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sweep/plan.h"
#include "sweep/spec.h"

namespace hils::sweep {

/// The KPIs the criteria and the report use, from a case's summary.json (NaN when absent).
struct CaseKpis {
  double depth_error_peak_m, depth_error_rms_m, velocity_error_peak_mps, rope_tension_peak_kN,
      rope_slack_events;
  /// By its summary.json key (KpiKeys()); NaN for an unknown key.
  double Get(const std::string& key) const;
};
CaseKpis NoKpis();
/// The KPI keys a report can map (--kpi), the default first.
const std::vector<std::string>& KpiKeys();
/// Reads CASE_DIR/summary.json; NoKpis() when it is absent or does not parse.
CaseKpis ReadCaseKpis(const std::string& case_dir);

/// The bounds a case missed, e.g. "depth_error_peak_m 0.1234 > 0.1"; empty: it meets them all.
std::vector<std::string> MissedCriteria(const Criteria& criteria, const CaseKpis& kpis);

/// One case as the report sees it.
struct CaseRecord {
  CaseState state = CaseState::kMissing;
  std::string error;
  CaseKpis kpis = NoKpis();
  std::vector<std::string> missed;  ///< MissedCriteria, for a done case
  bool meets() const { return state == CaseState::kDone && missed.empty(); }
};

enum class Verdict { kOperable, kNotOperable, kUnknown };

/// KPI statistics over a sea state's done seeds.
struct KpiStat {
  double mean = 0.0, max = 0.0;
  size_t n = 0;
};

struct SeaState {
  std::vector<std::pair<std::string, std::string>> values;  ///< vary keys but seed, as text
  std::vector<size_t> cases;                                ///< indices into the plan's cases
  size_t done = 0, failed = 0, not_run = 0, meeting = 0;
  Verdict verdict = Verdict::kUnknown;
  std::map<std::string, KpiStat> stats;  ///< by KPI key, over the done seeds
};

/// The seed key of a grid.
inline constexpr const char* kSeedKey = "seed";

/// The sea states of a plan, in the order of their first case. `records` in plan order.
std::vector<SeaState> GroupSeaStates(const Plan& plan, const std::vector<CaseRecord>& records);

/// The limiting value of `y_key` (Hs) per sea-state column: among `states` (one x value, one
/// panel), the highest y such that every state with y' <= y is operable. nullopt: the lowest is
/// not; *unknown is set when an unknown state stopped the walk.
std::optional<double> LimitingValue(const std::vector<const SeaState*>& states,
                                    const std::string& y_key, bool* unknown);

}  // namespace hils::sweep
