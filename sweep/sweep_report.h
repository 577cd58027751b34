// A sweep's tables and its operability report, from the folder alone (plan.json, each case's
// status.json and summary.json), so they work for the local and the Slurm engine alike.
//
//   DIR/sweep.csv          one row per case: id, the varied values, the KPIs, whether it meets
//                          the criteria, its state, wall time and error
//   DIR/operability.html   self-contained (inline SVG and CSS, no scripts, no network): the
//                          limiting Hs per Tp and heading, a heat map per heading of one KPI
//                          over Hs x Tp (the maximum across seeds, the mean beside it), every sea
//                          state's verdict and statistics across seeds, and the failed cases
#pragma once

#include <string>
#include <vector>

#include "sweep/operability.h"
#include "sweep/plan.h"

namespace hils::sweep {

/// Every case's state and KPIs, and the criteria it missed, in plan order.
std::vector<CaseRecord> LoadRecords(const Plan& plan);

/// The axes of the heat maps: y (Hs), x (Tp) and the keys that make one panel each (heading and
/// any other varied key but the seed). sea.hs_m / sea.height_m and sea.tp_s / sea.period_s when
/// varied, else the first varied keys; x is empty for a one-key grid.
struct Layout {
  std::string y_key, x_key;
  std::vector<std::string> panel_keys;
};
Layout ChooseLayout(const std::vector<std::string>& vary);

/// Writes DIR/sweep.csv; returns its path.
std::string WriteSweepCsv(const Plan& plan);

/// Writes DIR/operability.html with heat maps of `kpi` (KpiKeys()); returns its path. Throws
/// std::invalid_argument for an unknown KPI.
std::string WriteOperabilityReport(const Plan& plan, const std::string& kpi);

}  // namespace hils::sweep
