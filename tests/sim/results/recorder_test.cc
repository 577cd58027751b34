#include "sim/results/recorder.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hils::sim {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(RecorderTest, CsvHasContractColumnsAndEdgeUnits) {
  const std::string dir = testing::TempDir() + "/recorder_test";
  std::filesystem::remove_all(dir);
  {
    TimeseriesWriter w(dir, {{"scenario", "case_x"}});
    LogRow r;
    At(r.signals, Signal::kSimTime) = 1.5;
    At(r.signals, Signal::kVesselRoll) = 3.14159265358979323846 / 180.0;      // 1 deg
    At(r.signals, Signal::kRopeTension) = 1.5e6;                              // 1500 kN
    At(r.signals, Signal::kValveCmd) = -0.25;                                 // -25 %
    At(r.signals, Signal::kPlantStatus) = kStatusRunning | kStatusSafeState;  // 9
    r.target_depth_m = 197.1;
    // Handed to the OS at the first row kFlushInterval or more after the last hand-over (the
    // header's): the row is on disk before the writer closes. (A sleep lasts at least as long as
    // asked, so this cannot flake under load.)
    std::this_thread::sleep_for(TimeseriesWriter::kFlushInterval + std::chrono::milliseconds(5));
    w.Write(r);
    const Timeseries ts = ReadTimeseriesCsv(dir + "/timeseries.csv");
    ASSERT_EQ(ts.rows.size(), 1u);
    EXPECT_EQ(ts.columns, TimeseriesColumns());
    EXPECT_NEAR(ts.rows[0][ts.Column("vessel_roll_deg")], 1.0, 1e-5);
    EXPECT_NEAR(ts.rows[0][ts.Column("rope_tension_kN")], 1500.0, 1e-4);
    EXPECT_NEAR(ts.rows[0][ts.Column("valve_cmd_pct")], -25.0, 1e-4);
    EXPECT_NEAR(ts.rows[0][ts.Column("target_depth_m")], 197.1, 1e-9);
    // Issue 11: the status bits were missing from timeseries.csv; now an integer column.
    ASSERT_GE(ts.Column("plant_status"), 0);
    EXPECT_EQ(ts.rows[0][ts.Column("plant_status")], 9.0);
  }
  EXPECT_THAT(Slurp(dir + "/timeseries.csv"), ::testing::HasSubstr(",-25.0000,9\n"));
  EXPECT_EQ(Slurp(dir + "/timeseries.csv").rfind("# scenario: case_x\nt_s,", 0), 0u);
}

// Rows written faster than the flush interval are buffered, and all of them are in the file, the
// last one complete, once the writer closes (what the commands' SIGINT/SIGTERM handling reaches).
TEST(RecorderTest, BufferedRowsAreAllInTheFileAfterClose) {
  const std::string dir = testing::TempDir() + "/recorder_buffered";
  std::filesystem::remove_all(dir);
  const int n = 20000;
  {
    TimeseriesWriter w(dir, {});
    LogRow r;
    for (int i = 0; i < n; ++i) {
      At(r.signals, Signal::kSimTime) = 0.01 * i;
      w.Write(r);
    }
    EXPECT_EQ(w.rows(), n);
  }
  const Timeseries ts = ReadTimeseriesCsv(dir + "/timeseries.csv");
  ASSERT_EQ(ts.rows.size(), static_cast<size_t>(n));
  EXPECT_NEAR(ts.rows.back()[ts.Column("t_s")], 0.01 * (n - 1), 1e-9);
  const std::string text = Slurp(dir + "/timeseries.csv");
  EXPECT_EQ(text.back(), '\n');
}

// The paper's Table 2 figures (Zhao, Roh & Ham) belong to the case and to its paper/ twin.
TEST(RecorderTest, PaperFiguresOfACaseAndOfItsPaperScenario) {
  for (const char* name : {"case_1-3", "paper_case_1-3"}) {
    const PaperKpi k = PaperFigures(name);
    ASSERT_TRUE(k.uncontrolled_peak_m.has_value()) << name;
    EXPECT_EQ(*k.uncontrolled_peak_m, 2.4) << name;
    EXPECT_EQ(k.reduction_pct.value_or(0.0), 99.4) << name;
  }
  EXPECT_FALSE(PaperFigures("case_1-3_dnv").reduction_pct.has_value());
  EXPECT_FALSE(PaperFigures("paper_").reduction_pct.has_value());
}

TEST(RecorderTest, KpiPeakRmsAndSummary) {
  ErrorStats s;
  for (int k = 0; k < 1000; ++k) s.Add(0.5 * std::sin(2 * M_PI * k / 100.0));
  EXPECT_NEAR(s.peak(), 0.5, 1e-12);
  EXPECT_NEAR(s.rms(), 0.5 / std::sqrt(2.0), 1e-9);  // RMS of a sine = amplitude / sqrt 2
  RunSummary sum;
  sum.metadata["scenario"] = "case_1-3";
  sum.depth_error_m = s;
  const std::string dir = testing::TempDir() + "/recorder_summary";
  WriteSummaryJson(dir, sum);
  const std::string js = Slurp(dir + "/summary.json");
  EXPECT_NE(js.find("\"depth_error_peak_m\": 0.5"), std::string::npos) << js;
  EXPECT_NE(js.find("\"scenario\": \"case_1-3\""), std::string::npos);
}

// A run shorter than its evaluation window has no KPI: it says "not evaluated" (and why), and
// summary.json has null, never a perfect-looking 0 (`hils run --duration 2` printed 0.0000).
TEST(RecorderTest, NothingEvaluatedIsNotEvaluatedNeverZero) {
  RunSummary sum;
  sum.metadata["scenario"] = "case_1-3";
  sum.evaluation_start_s = 100.0;
  sum.duration_s = 2.0;
  SignalFrame f{};
  for (int k = 1; k <= 2000; ++k) {
    At(f, Signal::kSimTime) = k * 1e-3;
    At(f, Signal::kManifoldDepth) = 197.2;  // 0.1 m off, but before the window
    AddKpiSample(&sum, f);
  }
  EXPECT_EQ(sum.depth_error_m.count(), 0);
  EXPECT_TRUE(std::isnan(sum.depth_error_m.peak()));
  EXPECT_TRUE(std::isnan(sum.velocity_error_mps.rms()));
  const KpiFigures k = FiguresOf(sum);
  EXPECT_EQ(k.evaluated_samples, 0);
  EXPECT_TRUE(std::isnan(ReductionPct(k.depth_peak_m, 0.7)));
  const std::string table = FormatKpiTable(sum, &sum);
  EXPECT_NE(table.find("not evaluated: no plant step at t >= 100 s"), std::string::npos) << table;
  EXPECT_EQ(table.find("0.0000"), std::string::npos) << table;
  // The whole record did see the 2,000 steps: its column has the figure, the window's does not.
  EXPECT_EQ(sum.depth_error_whole_m.count(), 2000);
  EXPECT_THAT(table,
              ::testing::ContainsRegex("depth error peak \\[m\\] +not evaluated +197\\.2000"))
      << table;
  const std::string dir = testing::TempDir() + "/recorder_not_evaluated";
  WriteSummaryJson(dir, sum);
  const std::string js = Slurp(dir + "/summary.json");
  EXPECT_NE(js.find("\"depth_error_peak_m\": null"), std::string::npos) << js;
  EXPECT_NE(js.find("\"evaluated_samples\": 0"), std::string::npos) << js;
  EXPECT_NE(js.find("\"depth_error_peak_whole_m\": 197.2"), std::string::npos) << js;
  EXPECT_NE(js.find("\"whole_record_samples\": 2000"), std::string::npos) << js;
  // In the window, the same accumulator counts every step from evaluation_start_s on.
  At(f, Signal::kSimTime) = 100.0;
  AddKpiSample(&sum, f);
  EXPECT_EQ(sum.depth_error_m.count(), 1);
  EXPECT_NEAR(sum.depth_error_m.peak(), 197.2, 1e-12);  // reference depth 0 in this frame
}

// The rope KPIs against a hand-made tension record: the window's peak in kN, and each entry into
// slack (T <= 0) counted once however long the rope stays slack; the first numeric fault's time.
TEST(RecorderTest, RopeTensionPeakAndSlackEntriesOverTheWindow) {
  RunSummary sum;
  sum.evaluation_start_s = 1.0;
  SignalFrame f{};
  // t:     0.5   1.0  1.1  1.2  1.3  1.4  1.5  1.6
  // T, kN: 9000  1500 0    0    1600 -0   2500 1400   (the 9,000 is before the window)
  const double t_s[] = {0.5, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6};
  const double t_kN[] = {9000, 1500, 0, 0, 1600, -0.0, 2500, 1400};
  for (int i = 0; i < 8; ++i) {
    At(f, Signal::kSimTime) = t_s[i];
    At(f, Signal::kRopeTension) = t_kN[i] * 1e3;
    At(f, Signal::kPlantStatus) = t_s[i] >= 1.5 ? double{kStatusNumericFault} : 0.0;
    AddKpiSample(&sum, f);
  }
  EXPECT_DOUBLE_EQ(sum.rope.tension_peak_kN(), 2500.0);
  EXPECT_EQ(sum.rope.slack_events(), 2);
  EXPECT_DOUBLE_EQ(sum.numeric_fault_t_s, 1.5);
  const std::string dir = testing::TempDir() + "/recorder_rope";
  WriteSummaryJson(dir, sum);
  const std::string js = Slurp(dir + "/summary.json");
  EXPECT_NE(js.find("\"rope_tension_peak_kN\": 2500,"), std::string::npos) << js;
  EXPECT_NE(js.find("\"rope_slack_events\": 2"), std::string::npos) << js;
  EXPECT_NE(js.find("\"numeric_fault_t_s\": 1.5"), std::string::npos) << js;
  // No sample in the window: not evaluated (null), no slack; no fault, no key.
  RunSummary none;
  none.evaluation_start_s = 100.0;
  At(f, Signal::kPlantStatus) = 0;
  AddKpiSample(&none, f);
  EXPECT_TRUE(std::isnan(none.rope.tension_peak_kN()));
  WriteSummaryJson(dir, none);
  const std::string js0 = Slurp(dir + "/summary.json");
  EXPECT_NE(js0.find("\"rope_tension_peak_kN\": null"), std::string::npos) << js0;
  EXPECT_EQ(js0.find("numeric_fault_t_s"), std::string::npos) << js0;
}

// Both windows of the one accumulator against closed forms. 200 s at 1 ms (AddKpiSample sees
// t = k dt, k = 1..200000, as after each plant step), evaluation from 100 s. Depth error: a
// sinusoid of period 10 s whose amplitude is A1 = 0.3 m before 100 s (a start transient) and
// A2 = 0.1 m after; velocity error: B cos(w t), B = 0.02 m/s, throughout. Over whole periods the
// sampled mean of sin^2 is exactly 1/2, so
//   window: peak A2, RMS A2 / sqrt 2;  whole record: peak A1, RMS sqrt((A1^2 + A2^2) / 4);
//   velocity: peak B and RMS B / sqrt 2 in both.
// (The window holds one sample more than its 10 whole periods, at a zero of the sine: its RMS
// is A2 sqrt(50000 / 100001), within 1e-5 of A2 / sqrt 2.)
TEST(RecorderTest, KpiOverTheEvaluationWindowAndTheWholeRecordOfASinusoid) {
  const double dt = 1e-3, period = 10.0, w = 2 * M_PI / period;
  const double a1 = 0.3, a2 = 0.1, b = 0.02, depth = 197.1, speed = 0.1;
  RunSummary sum;
  sum.metadata["scenario"] = "case_x";
  sum.evaluation_start_s = 100.0;
  sum.duration_s = 200.0;
  SignalFrame f{};
  for (long k = 1; k <= 200000; ++k) {
    const double t = k * dt;
    At(f, Signal::kSimTime) = t;
    At(f, Signal::kReferenceDepth) = depth;
    At(f, Signal::kManifoldDepth) = depth + (t < 100.0 - 1e-9 ? a1 : a2) * std::sin(w * t);
    At(f, Signal::kLoweringSpeed) = speed;
    At(f, Signal::kManifoldVelocity) = speed + b * std::cos(w * t);
    AddKpiSample(&sum, f);
  }
  EXPECT_EQ(sum.depth_error_m.count(), 100001);
  EXPECT_EQ(sum.depth_error_whole_m.count(), 200000);
  EXPECT_NEAR(sum.depth_error_m.peak(), a2, 1e-9);
  EXPECT_NEAR(sum.depth_error_m.rms(), a2 / std::sqrt(2.0), 1e-5 * a2);
  EXPECT_NEAR(sum.depth_error_whole_m.peak(), a1, 1e-9);
  EXPECT_NEAR(sum.depth_error_whole_m.rms(), std::sqrt((a1 * a1 + a2 * a2) / 4.0), 1e-9);
  EXPECT_NEAR(sum.velocity_error_mps.peak(), b, 1e-9);
  EXPECT_NEAR(sum.velocity_error_mps.rms(), b / std::sqrt(2.0), 1e-5 * b);
  EXPECT_NEAR(sum.velocity_error_whole_mps.peak(), b, 1e-9);
  EXPECT_NEAR(sum.velocity_error_whole_mps.rms(), b / std::sqrt(2.0), 1e-9);

  // The figures a table shows, and summary.json, carry both windows.
  const KpiFigures k = FiguresOf(sum);
  EXPECT_EQ(k.whole_samples, 200000);
  EXPECT_NEAR(k.depth_peak_whole_m, a1, 1e-9);
  EXPECT_NEAR(k.velocity_rms_whole_mps, b / std::sqrt(2.0), 1e-9);
  const std::string dir = testing::TempDir() + "/recorder_both_windows";
  WriteSummaryJson(dir, sum);
  const std::string js = Slurp(dir + "/summary.json");
  const auto json_number = [&](const std::string& key) {
    const size_t at = js.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key << " missing in " << js;
    return at == std::string::npos ? std::nan("") : std::stod(js.substr(at + key.size() + 4));
  };
  EXPECT_NEAR(json_number("depth_error_peak_m"), a2, 1e-8);
  EXPECT_NEAR(json_number("depth_error_rms_m"), a2 / std::sqrt(2.0), 1e-5 * a2);
  EXPECT_NEAR(json_number("depth_error_peak_whole_m"), a1, 1e-8);
  EXPECT_NEAR(json_number("depth_error_rms_whole_m"), std::sqrt((a1 * a1 + a2 * a2) / 4.0), 1e-8);
  EXPECT_NEAR(json_number("velocity_error_peak_whole_mps"), b, 1e-8);
  EXPECT_NEAR(json_number("velocity_error_rms_whole_mps"), b / std::sqrt(2.0), 1e-8);
  EXPECT_EQ(json_number("evaluated_samples"), 100001);
  EXPECT_EQ(json_number("whole_record_samples"), 200000);

  // The text table: the window's column and the whole record's, against itself uncontrolled
  // at twice the error (reduction 50 % in both windows).
  RunSummary base = sum;
  base.depth_error_m = ErrorStats{};
  base.depth_error_whole_m = ErrorStats{};
  for (double e : {2 * a2, -2 * a1}) base.depth_error_whole_m.Add(e);
  base.depth_error_m.Add(2 * a2);
  const std::string table = FormatKpiTable(sum, &base);
  EXPECT_THAT(table, ::testing::ContainsRegex("t >= 100 s +whole record +paper")) << table;
  EXPECT_THAT(table, ::testing::ContainsRegex("depth error peak \\[m\\] +0\\.1000 +0\\.3000"))
      << table;
  EXPECT_THAT(table, ::testing::ContainsRegex("depth error RMS \\[m\\] +0\\.0707 +0\\.1581"))
      << table;
  EXPECT_THAT(table, ::testing::ContainsRegex("uncontrolled peak error +0\\.2000 +0\\.6000"))
      << table;
  EXPECT_THAT(table, ::testing::ContainsRegex("heave-error reduction \\[%\\] +50\\.00 +50\\.00"))
      << table;
}

}  // namespace
}  // namespace hils::sim
