// Running a sweep's cases: the one case function both engines call (so the local engine and a
// Slurm array task, `hils sweep exec`, write byte-identical results), a pool of N cases at a time,
// the local engine and one exec task.
//
// A case that fails (its scenario or plant cannot be built, an exception, a numeric fault, the
// PLC in STOP) is recorded as failed with its error; it never stops the others. A stop request
// (Ctrl-C) takes no new case and ends the running ones early, each recorded as failed
// ("interrupted"): nothing is done that did not run to its end, and --resume reruns it.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sweep/plan.h"
#include "sweep/spec.h"

namespace hils::sweep {

/// Runs case `c` into DIR/cases/ID: status running, the resolved scenario.yaml, the usual results
/// (timeseries.csv, summary.json, ...), then status done or failed. Returns the final status.
CaseStatus RunSweepCase(const SweepSpec& spec, const SweepCase& c, const std::string& dir,
                        const std::atomic<bool>* stop);

/// Counts of a set of cases by state.
struct StateCounts {
  size_t done = 0, failed = 0, running = 0, missing = 0;
};
/// The state of every case of the plan (index order).
std::vector<CaseStatus> ReadStatuses(const std::string& dir, const std::vector<SweepCase>& cases);
StateCounts Count(const std::vector<CaseStatus>& statuses);

/// Told after each case: the case, its status, and how many of the selected cases have ended.
using CaseCallback =
    std::function<void(const SweepCase&, const CaseStatus&, size_t ended, size_t selected)>;

/// Runs `selected` (indices into `cases`), `jobs` at a time; returns when all have ended or, after
/// a stop, when the running ones have.
void RunCases(const SweepSpec& spec, const std::vector<SweepCase>& cases,
              const std::vector<size_t>& selected, const std::string& dir, int jobs,
              const std::atomic<bool>* stop, const CaseCallback& on_case);

struct LocalOptions {
  std::string dir;
  int jobs = 1;
  bool resume = false;  ///< run only the missing and failed cases of an existing plan
  const std::atomic<bool>* stop = nullptr;
  CaseCallback on_case;
  /// Told once the plan is written, with the number of cases to run.
  std::function<void(size_t total, size_t selected)> on_start;
};

/// Writes DIR/plan.json (a fresh DIR, or with resume the same plan), runs the cases, writes
/// DIR/sweep.csv. Throws std::runtime_error (or config::ConfigError) when it cannot start.
StateCounts RunLocal(const SweepSpec& spec, const LocalOptions& options);

/// Writes DIR/plan.json for `spec` (checking every value loads, sweep/spec.h ExpandAndCheck), or
/// with resume checks the one there is the same; returns the grid.
std::vector<SweepCase> PreparePlan(const SweepSpec& spec, const std::string& dir, bool resume);

/// The cases a run takes: those with index % tasks == task that are not done.
std::vector<size_t> PendingCases(const std::vector<CaseStatus>& statuses, int task, int tasks);

/// `hils sweep exec DIR --task K --tasks N`: one Slurm array task; runs its pending cases.
StateCounts ExecTask(const std::string& dir, int task, int tasks, int jobs,
                     const std::atomic<bool>* stop, const CaseCallback& on_case);

}  // namespace hils::sweep
