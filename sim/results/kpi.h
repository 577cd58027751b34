// Key performance indicators of a run, as the paper judges them (Tables 2 and 3).
//
// Depth error        e_d(t) = manifold_depth(t) - target_depth(t)              [m]
// Velocity error     e_v(t) = manifold_velocity(t) - lowering_speed(t)         [m/s]
// Peak = max |e| and RMS = sqrt(mean e^2), over two windows of the same samples (every plant
// step): the evaluation window t >= evaluation.start_s (after the start ramp and the roll
// transient; the headline, compared with the paper) and the whole record (every step from the
// first, start transient included). Reduction of a controlled run against the same case
// uncontrolled: 1 - peak_ctrl / peak_unctrl, over the same window.
//
// Rope, over the evaluation window too: the peak tension T [kN], and the slack events, each an
// entry into slack, T <= kRopeSlackTension_N (the plant's own slack test, sim/rope/rope.h: a
// slack rope pulls nothing). A window that opens on a slack rope counts that as one event.
// Numeric faults: the plant time of the first step whose status has the numeric-fault bit.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/signals.h"

namespace hils::sim {

/// Streaming accumulator of a peak and an RMS. With no sample, both are NaN ("not evaluated",
/// null in summary.json), never a perfect-looking 0.
class ErrorStats {
 public:
  void Add(double e);
  double peak() const;
  double rms() const;
  long count() const { return n_; }

 private:
  double peak_ = 0.0;
  double sum_sq_ = 0.0;
  long n_ = 0;
};

/// A rope tension at or below this is slack, N.
inline constexpr double kRopeSlackTension_N = 0.0;

/// Streaming peak tension and count of entries into slack (T <= kRopeSlackTension_N).
class RopeStats {
 public:
  void Add(double tension_N);
  double tension_peak_kN() const;  ///< NaN with no sample
  long slack_events() const { return slack_events_; }

 private:
  double peak_N_ = 0.0;
  long n_ = 0;
  long slack_events_ = 0;
  bool slack_ = false;  // the last sample's state
};

/// One scripted fault of the run and the first reaction seen after its start (gateway runs).
struct FaultReport {
  std::string kind;         // e.g. "sensor_freeze"
  std::string signal;       // sensor faults; empty otherwise
  std::string description;  // sim::DescribeFault
  double at_s = 0.0, duration_s = 0.0, value = 0.0;
  std::string reaction;  // "safe state" | "valve_cmd 0" | "" (none seen before the run ended)
  double reaction_t_s = std::numeric_limits<double>::quiet_NaN();  // plant time; NaN: none
};

/// Everything summary.json holds.
struct RunSummary {
  std::map<std::string, std::string> metadata;  // scenario, controller, seed, step_s, ...
  double evaluation_start_s = 0.0;
  double duration_s = 0.0;
  ErrorStats depth_error_m;             // evaluation window, t >= evaluation_start_s
  ErrorStats velocity_error_mps;        // evaluation window
  ErrorStats depth_error_whole_m;       // whole record, every plant step
  ErrorStats velocity_error_whole_mps;  // whole record
  bool lowering = false;                // cases 2-x: velocity error is the headline KPI
  RopeStats rope;                       // evaluation window
  double numeric_fault_t_s = std::numeric_limits<double>::quiet_NaN();  // first one; NaN: none
  std::map<std::string, double> extra;  // e.g. loop latency, late steps, warnings
  std::vector<FaultReport> faults;      // scripted faults (summary.json "faults", when any)
};

/// The one KPI accumulator, for the offline run and the gateway alike: called once per plant
/// step with the plant's true signals; adds e_d and e_v to the whole-record statistics always,
/// and to the evaluation-window statistics (errors and rope) when sim_time >= evaluation_start_s
/// (less 1 ns, so a window that starts on a step includes it); notes the first numeric fault.
void AddKpiSample(RunSummary* summary, const SignalFrame& truth);

/// The paper's published figure for a case, where the paper gives one.
struct PaperKpi {
  std::optional<double> uncontrolled_peak_m;  // Table 2, heave error without AHC
  std::optional<double> reduction_pct;        // heave (1-x) or lowering-velocity (2-x) reduction
};
/// Paper figures by scenario name ("case_1-1" ..., the paper/ scenarios' "paper_case_1-1" and the
/// realistic/ twins' "realistic_case_1-1" ...); empty optionals where the paper gives none.
PaperKpi PaperFigures(const std::string& scenario_name);

/// The figures a KPI table shows, from a RunSummary or read back from summary.json.
struct KpiFigures {
  std::string name;         // case name, e.g. "case_1-3"
  std::string controller;   // label, e.g. "reference" or "softplc, mode ahc"
  std::string instruments;  // "ideal instruments, depth measured", ...; "" if unknown
  double evaluation_start_s = 0.0, duration_s = 0.0;
  bool lowering = false;
  // Evaluation window t >= evaluation_start_s.
  double depth_peak_m = 0.0, depth_rms_m = 0.0, velocity_peak_mps = 0.0, velocity_rms_mps = 0.0;
  long evaluated_samples = 0;  // plant steps in the window; 0: every KPI above is NaN
  // Whole record (every plant step).
  double depth_peak_whole_m = 0.0, depth_rms_whole_m = 0.0;
  double velocity_peak_whole_mps = 0.0, velocity_rms_whole_mps = 0.0;
  long whole_samples = 0;  // plant steps in the record; 0: the whole-record KPIs are NaN
  /// The headline peak: the lowering-velocity error for cases 2-x, else the depth error.
  double headline_peak() const { return lowering ? velocity_peak_mps : depth_peak_m; }
  /// The same over the whole record.
  double headline_peak_whole() const {
    return lowering ? velocity_peak_whole_mps : depth_peak_whole_m;
  }
};
KpiFigures FiguresOf(const RunSummary& run);
/// Peak-error reduction of `run` against `uncontrolled`, %: 100 (1 - peak / peak_uncontrolled);
/// NaN when either was not evaluated or the uncontrolled peak is not positive.
double ReductionPct(double peak, double uncontrolled_peak);

/// A plain-text KPI table of this run beside the paper's figures (and the reduction against the
/// same case uncontrolled, when given): one column for the evaluation window, one for the whole
/// record; "not evaluated" where a window has no sample.
std::string FormatKpiTable(const KpiFigures& run, const KpiFigures* uncontrolled);
std::string FormatKpiTable(const RunSummary& run, const RunSummary* uncontrolled);

}  // namespace hils::sim
