#include "sim/results/kpi.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

namespace hils::sim {

void AddKpiSample(RunSummary* summary, const SignalFrame& truth) {
  const double e_d = At(truth, Signal::kManifoldDepth) - At(truth, Signal::kReferenceDepth);
  const double e_v = At(truth, Signal::kManifoldVelocity) - At(truth, Signal::kLoweringSpeed);
  summary->depth_error_whole_m.Add(e_d);
  summary->velocity_error_whole_mps.Add(e_v);
  const double t = At(truth, Signal::kSimTime);
  const auto status = static_cast<uint32_t>(At(truth, Signal::kPlantStatus));
  if ((status & kStatusNumericFault) && std::isnan(summary->numeric_fault_t_s)) {
    summary->numeric_fault_t_s = t;
  }
  if (t < summary->evaluation_start_s - 1e-9) return;
  summary->depth_error_m.Add(e_d);
  summary->velocity_error_mps.Add(e_v);
  summary->rope.Add(At(truth, Signal::kRopeTension));
}

void RopeStats::Add(double tension_N) {
  peak_N_ = n_ ? std::max(peak_N_, tension_N) : tension_N;
  ++n_;
  const bool slack = tension_N <= kRopeSlackTension_N;
  if (slack && !slack_) ++slack_events_;
  slack_ = slack;
}

double RopeStats::tension_peak_kN() const {
  return n_ ? peak_N_ * 1e-3 : std::numeric_limits<double>::quiet_NaN();
}

void ErrorStats::Add(double e) {
  peak_ = std::max(peak_, std::abs(e));
  sum_sq_ += e * e;
  ++n_;
}

double ErrorStats::peak() const { return n_ ? peak_ : std::numeric_limits<double>::quiet_NaN(); }
double ErrorStats::rms() const {
  return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_))
            : std::numeric_limits<double>::quiet_NaN();
}

PaperKpi PaperFigures(const std::string& scenario_name) {
  // config/scenarios/paper/ (names paper_case_1-x) are the paper's cases as best inferred;
  // config/scenarios/realistic/ (realistic_case_x-y) the cases on realistic instruments.
  std::string_view case_name = scenario_name;
  for (std::string_view prefix : {"paper_", "realistic_"}) {
    if (case_name.starts_with(prefix)) case_name.remove_prefix(prefix.size());
  }
  // Zhao, Roh & Ham: uncontrolled manifold heave errors of cases 1-1..1-3 and the AHC reductions.
  if (case_name == "case_1-1") return {0.43, 98.3};
  if (case_name == "case_1-2") return {1.5, 99.4};
  if (case_name == "case_1-3") return {2.4, 99.4};
  if (case_name == "case_1-4") return {std::nullopt, 90.3};
  return {};
}

KpiFigures FiguresOf(const RunSummary& run) {
  const auto get = [&](const std::string& k) {
    auto it = run.metadata.find(k);
    return it == run.metadata.end() ? std::string("?") : it->second;
  };
  KpiFigures k;
  k.name = get("scenario");
  k.controller = get("controller");
  if (run.metadata.count("instruments")) {
    k.instruments = "instruments " + run.metadata.at("instruments");
    if (run.metadata.count("depth_source")) {
      k.instruments += ", depth " + run.metadata.at("depth_source");
    }
  }
  k.evaluation_start_s = run.evaluation_start_s;
  k.duration_s = run.duration_s;
  k.lowering = run.lowering;
  k.depth_peak_m = run.depth_error_m.peak();
  k.depth_rms_m = run.depth_error_m.rms();
  k.velocity_peak_mps = run.velocity_error_mps.peak();
  k.velocity_rms_mps = run.velocity_error_mps.rms();
  k.evaluated_samples = run.depth_error_m.count();
  k.depth_peak_whole_m = run.depth_error_whole_m.peak();
  k.depth_rms_whole_m = run.depth_error_whole_m.rms();
  k.velocity_peak_whole_mps = run.velocity_error_whole_mps.peak();
  k.velocity_rms_whole_mps = run.velocity_error_whole_mps.rms();
  k.whole_samples = run.depth_error_whole_m.count();
  return k;
}

double ReductionPct(double peak, double uncontrolled_peak) {
  return uncontrolled_peak > 0 ? 100.0 * (1.0 - peak / uncontrolled_peak)
                               : std::numeric_limits<double>::quiet_NaN();
}

std::string FormatKpiTable(const KpiFigures& run, const KpiFigures* uncontrolled) {
  const PaperKpi paper = PaperFigures(run.name);
  const auto opt = [](std::optional<double> v, int prec) {
    return v ? fmt::format("{:.{}f}", *v, prec) : std::string("-");
  };
  const auto cell = [](double v, int prec) {
    return std::isfinite(v) ? fmt::format("{:.{}f}", v, prec) : std::string("not evaluated");
  };
  // One row: the evaluation window, the whole record, the paper's figure (a steady-state one,
  // so it belongs to the evaluation window).
  const auto row = [&](std::string_view label, double window, double whole, int prec,
                       const std::string& ref) {
    return fmt::format("  {:<37} {:>13} {:>13} {:>10}\n", label, cell(window, prec),
                       cell(whole, prec), ref);
  };
  std::string out =
      fmt::format("{} (controller {}{}, evaluation t >= {:.0f} s of {:.0f} s)\n", run.name,
                  run.controller, run.instruments.empty() ? "" : ", " + run.instruments,
                  run.evaluation_start_s, run.duration_s);
  if (run.evaluated_samples == 0) {
    out += fmt::format(
        "  not evaluated: no plant step at t >= {:g} s (evaluation.start_s) in a run of {:g} s\n",
        run.evaluation_start_s, run.duration_s);
  } else if (uncontrolled && uncontrolled->evaluated_samples == 0) {
    out += "  reduction not evaluated: the uncontrolled run has no sample in the window\n";
  }
  out += fmt::format("  {:<37} {:>13} {:>13} {:>10}\n", "KPI",
                     fmt::format("t >= {:g} s", run.evaluation_start_s), "whole record", "paper");
  out += row("depth error peak [m]", run.depth_peak_m, run.depth_peak_whole_m, 4,
             uncontrolled ? "-" : opt(paper.uncontrolled_peak_m, 2));
  out += row("depth error RMS [m]", run.depth_rms_m, run.depth_rms_whole_m, 4, "-");
  if (run.lowering) {
    out += row("lowering-velocity error peak [m/s]", run.velocity_peak_mps,
               run.velocity_peak_whole_mps, 4, "-");
    out += row("lowering-velocity error RMS [m/s]", run.velocity_rms_mps,
               run.velocity_rms_whole_mps, 4, "-");
  }
  if (uncontrolled) {
    const double base = uncontrolled->headline_peak();
    const double base_whole = uncontrolled->headline_peak_whole();
    out += row("uncontrolled peak error", base, base_whole, 4,
               run.lowering ? "-" : opt(paper.uncontrolled_peak_m, 2));
    out += row(run.lowering ? "lowering-velocity error reduction [%]" : "heave-error reduction [%]",
               ReductionPct(run.headline_peak(), base),
               ReductionPct(run.headline_peak_whole(), base_whole), 2, opt(paper.reduction_pct, 1));
    if (run.lowering) {
      out += row("heave-error reduction [%]",
                 ReductionPct(run.depth_peak_m, uncontrolled->depth_peak_m),
                 ReductionPct(run.depth_peak_whole_m, uncontrolled->depth_peak_whole_m), 2, "-");
    }
  }
  return out;
}

std::string FormatKpiTable(const RunSummary& run, const RunSummary* uncontrolled) {
  const KpiFigures base = uncontrolled ? FiguresOf(*uncontrolled) : KpiFigures{};
  return FormatKpiTable(FiguresOf(run), uncontrolled ? &base : nullptr);
}

}  // namespace hils::sim
