// The sweep folder's contract (docs/sweep.md), which the local engine, `hils sweep exec` (one
// Slurm array task) and `status`/`report` share:
//
//   DIR/plan.json              the expanded grid, written once: {"spec", "base", "controller",
//                              "duration_s", "vary": [keys], "criteria": {...}, "cases": [{"id":
//                              "0007", "index": 7, "values": {"sea.hs_m": 1.0, ..., "seed": 2}}]}
//   DIR/cases/ID/status.json   {"state": "running"|"done"|"failed", "error", "wall_s", "host"},
//                              written atomically (temp file + rename); absent: not run
//   DIR/cases/ID/...           the case's results (timeseries.csv, summary.json, scenario.yaml)
//   DIR/sweep.csv, DIR/operability.html   written by the local engine and `hils sweep report`
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "config/loader/json_reader.h"
#include "sweep/spec.h"

namespace hils::sweep {

/// plan.json's text for a spec and its grid (a stable order: index order, keys in file order).
std::string PlanJson(const SweepSpec& spec, const std::vector<SweepCase>& cases);

/// One case as plan.json states it.
struct PlanCase {
  std::string id;
  size_t index = 0;
  std::vector<std::pair<std::string, config::JsonValue>> values;  ///< in `vary` order
  /// The value of `key` as a number; NaN when absent or not a number.
  double Number(const std::string& key) const;
  /// The value of `key` as the report writes it (a number without trailing zeros, a string).
  std::string Text(const std::string& key) const;
};

/// plan.json read back (status and report need nothing else).
struct Plan {
  std::string dir;
  std::string spec, base, controller;
  double duration_s = 0.0;
  std::vector<std::string> vary;
  Criteria criteria;
  std::vector<PlanCase> cases;
};

/// Reads DIR/plan.json; throws std::runtime_error("DIR/plan.json: ...") when absent or malformed.
Plan ReadPlan(const std::string& dir);

/// The plan and the spec it was written from, checked to agree (exec, --resume): the spec is
/// read again and its plan must be byte-identical to DIR/plan.json.
struct Sweep {
  SweepSpec spec;
  std::vector<SweepCase> cases;
};
Sweep OpenSweep(const std::string& dir);

/// DIR/cases/ID.
std::string CaseDir(const std::string& dir, const std::string& id);

enum class CaseState { kMissing, kRunning, kDone, kFailed };
/// "missing" | "running" | "done" | "failed".
std::string StateName(CaseState s);

struct CaseStatus {
  CaseState state = CaseState::kMissing;
  std::string error;  ///< failed: what went wrong
  double wall_s = 0.0;
  std::string host;
};

/// Writes CASE_DIR/status.json atomically.
void WriteCaseStatus(const std::string& case_dir, const CaseStatus& status);
/// Reads CASE_DIR/status.json: kMissing when absent; a file that does not parse is kFailed with
/// the reason (a run killed while writing leaves none: the rename is atomic).
CaseStatus ReadCaseStatus(const std::string& case_dir);

}  // namespace hils::sweep
