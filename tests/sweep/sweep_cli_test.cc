// `hils sweep` as a user runs it, on small real sweeps (reference cases of 20 s plant time, one
// soft-PLC case): the folder contract, sweep.csv, status, a failing case among good ones,
// --resume after a failed and a deleted case, `exec` giving the local engine's files, Ctrl-C.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/results/report.h"
#include "sweep/plan.h"
#include "tests/apps/hils_cli.h"

namespace hils::sweep {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kBase = std::string(HILS_SOURCE_DIR) + "/config/scenarios/case_1-4.yaml";

std::string Dir() {
  const std::string d = ::testing::TempDir() + "/sweep_cli_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                        std::to_string(getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A spec of `controller` over `duration_s` with the evaluation from 5 s, varying `vary`.
std::string Spec(const std::string& dir, const std::string& controller, double duration_s,
                 const std::string& vary, const std::string& name = "spec.yaml") {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << "base: " << kBase << "\ncontroller: " << controller
                      << "\nduration_s: " << duration_s
                      << "\nset:\n  evaluation.start_s: 5\nvary:\n"
                      << vary << "criteria:\n  depth_error_peak_m: 0.10\n  rope_slack: false\n"
                      << "  tension_max_kN: 3000\n";
  return path;
}

const char* kFourCases = "  sea.hs_m: [0.5, 1.0]\n  seed: [1, 2]\n";

TEST(SweepCliTest, FourCasesWriteTheFolderContract) {
  const std::string d = Dir(), out = d + "/out";
  const auto r =
      testing::Hils("sweep " + Spec(d, "reference", 20, kFourCases) + " --out " + out + " -j2");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("4 done, 0 failed"));
  const Plan plan = ReadPlan(out);
  ASSERT_EQ(plan.cases.size(), 4u);
  EXPECT_EQ(plan.cases[3].id, "0003");
  EXPECT_EQ(plan.cases[3].Number("sea.hs_m"), 1.0);
  EXPECT_EQ(plan.cases[3].Number("seed"), 2.0);
  EXPECT_THAT(Read(out + "/plan.json"),
              HasSubstr("{\"id\": \"0001\", \"index\": 1, \"values\": {\"sea.hs_m\": 0.5, "
                        "\"seed\": 2}}"));
  for (const PlanCase& c : plan.cases) {
    const std::string cd = CaseDir(out, c.id);
    EXPECT_TRUE(fs::exists(cd + "/timeseries.csv")) << cd;
    EXPECT_TRUE(fs::exists(cd + "/scenario.yaml")) << cd;
    EXPECT_EQ(ReadCaseStatus(cd).state, CaseState::kDone) << cd;
    const sim::SummaryJson s = sim::ReadSummaryJson(cd + "/summary.json");
    EXPECT_GT(s.numbers.at("rope_tension_peak_kN"), 1000.0);
    EXPECT_EQ(s.numbers.at("rope_slack_events"), 0.0);
  }
  EXPECT_THAT(Read(CaseDir(out, "0000") + "/status.json"),
              HasSubstr("{\"state\": \"done\", \"error\": \"\", \"wall_s\": "));
  const std::string csv = Read(out + "/sweep.csv");
  EXPECT_THAT(csv, HasSubstr("id,sea.hs_m,seed,depth_error_peak_m,"));
  EXPECT_THAT(csv, HasSubstr("\n0002,1,1,"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), ','), 5 * 11);  // 12 columns
  const std::string html = Read(out + "/operability.html");
  EXPECT_THAT(html, HasSubstr("<table id=\"limits\">"));
  EXPECT_THAT(html, HasSubstr("class=\"heatmap\""));
  EXPECT_THAT(html, Not(HasSubstr("http://")));  // self-contained
  const auto st = testing::Hils("sweep status " + out);
  EXPECT_EQ(st.exit_code, 0);
  EXPECT_THAT(st.out, HasSubstr("4 cases: 4 done, 0 failed, 0 running, 0 missing"));

  // The same folder again is refused; --resume with nothing left to run runs nothing.
  const auto again = testing::Hils("sweep " + d + "/spec.yaml --out " + out);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_THAT(again.out, HasSubstr("plan.json exists"));
  const auto none = testing::Hils("sweep " + d + "/spec.yaml --out " + out + " --resume");
  EXPECT_EQ(none.exit_code, 0) << none.out;
  EXPECT_THAT(none.out, HasSubstr("4 cases, 0 to run"));
}

TEST(SweepCliTest, AFailingCaseIsRecordedAndTheOthersComplete) {
  const std::string d = Dir(), out = d + "/out";
  // 3,000 t on this hull is more than the ship carries: the plant cannot be built.
  const auto r = testing::Hils("sweep " +
                               Spec(d, "reference", 20,
                                    "  manifold.mass_t: [3000, 175]\n"
                                    "  seed: [1]\n") +
                               " --out " + out + " -j2");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("0000 failed"));
  EXPECT_EQ(ReadCaseStatus(CaseDir(out, "0001")).state, CaseState::kDone);
  const CaseStatus f = ReadCaseStatus(CaseDir(out, "0000"));
  EXPECT_EQ(f.state, CaseState::kFailed);
  EXPECT_THAT(f.error, HasSubstr("BalancedBarge"));
  const auto st = testing::Hils("sweep status " + out);
  EXPECT_THAT(st.out, HasSubstr("2 cases: 1 done, 1 failed, 0 running, 0 missing"));
  EXPECT_THAT(st.out, HasSubstr("0000 (manifold.mass_t 3000, seed 1): BalancedBarge"));
  EXPECT_THAT(Read(out + "/sweep.csv"), HasSubstr(",failed,"));
  const std::string html = Read(out + "/operability.html");
  EXPECT_THAT(html, HasSubstr("<table id=\"failed\">"));
  EXPECT_THAT(html, HasSubstr("BalancedBarge"));
}

TEST(SweepCliTest, ResumeRerunsTheFailedAndMissingCasesOnly) {
  const std::string d = Dir(), out = d + "/out";
  const std::string spec = Spec(d, "reference", 20, kFourCases);
  ASSERT_EQ(testing::Hils("sweep " + spec + " --out " + out + " -j2").exit_code, 0);
  const std::string kept = Read(CaseDir(out, "0000") + "/status.json");
  const std::string ts2 = Read(CaseDir(out, "0002") + "/timeseries.csv");
  // 0001 failed, 0002 never ran.
  CaseStatus failed;
  failed.state = CaseState::kFailed;
  failed.error = "made to fail";
  WriteCaseStatus(CaseDir(out, "0001"), failed);
  fs::remove_all(CaseDir(out, "0002"));
  EXPECT_THAT(testing::Hils("sweep status " + out).out,
              HasSubstr("2 done, 1 failed, 0 running, 1 missing"));
  const auto r = testing::Hils("sweep " + spec + " --out " + out + " --resume -j2");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("4 cases, 2 to run"));
  EXPECT_THAT(r.out, HasSubstr("0001 done"));
  EXPECT_THAT(r.out, HasSubstr("0002 done"));
  EXPECT_THAT(r.out, Not(HasSubstr("0000 done")));
  EXPECT_EQ(Read(CaseDir(out, "0000") + "/status.json"), kept);    // not rerun
  EXPECT_EQ(Read(CaseDir(out, "0002") + "/timeseries.csv"), ts2);  // deterministic
  EXPECT_THAT(testing::Hils("sweep status " + out).out, HasSubstr("4 done, 0 failed"));
}

TEST(SweepCliTest, ExecTasksWriteWhatTheLocalEngineWrites) {
  const std::string d = Dir(), out = d + "/out";
  const std::string spec = Spec(d, "reference", 20, kFourCases);
  ASSERT_EQ(testing::Hils("sweep " + spec + " --out " + out + " -j2").exit_code, 0);
  const std::string ts1 = Read(CaseDir(out, "0001") + "/timeseries.csv");
  const sim::SummaryJson s1 = sim::ReadSummaryJson(CaseDir(out, "0001") + "/summary.json");
  fs::remove_all(CaseDir(out, "0001"));
  fs::remove_all(CaseDir(out, "0003"));
  // Task 0 of 2 owns 0000 and 0002, both done: it runs nothing. Task 1 runs 0001 and 0003, from
  // another working directory.
  const auto t0 = testing::Hils("sweep exec " + out + " --task 0 --tasks 2");
  EXPECT_EQ(t0.exit_code, 0) << t0.out;
  EXPECT_THAT(t0.out, HasSubstr("task 0/2: 2 done, 0 failed, 0 not run"));
  const auto t1 = testing::Hils("sweep exec " + out + " --task 1 --tasks 2");
  const auto t1b =
      testing::Hils("sweep exec " + fs::absolute(out).string() + " --task 1 --tasks 2");
  EXPECT_EQ(t1.exit_code, 0) << t1.out;
  EXPECT_THAT(t1.out, HasSubstr("0001 done"));
  EXPECT_THAT(t1b.out, HasSubstr("task 1/2: 2 done"));  // nothing left to run
  EXPECT_EQ(Read(CaseDir(out, "0001") + "/timeseries.csv"), ts1);
  const sim::SummaryJson s2 = sim::ReadSummaryJson(CaseDir(out, "0001") + "/summary.json");
  for (const char* k : {"depth_error_peak_m", "depth_error_rms_m", "rope_tension_peak_kN",
                        "rope_slack_events", "velocity_error_peak_mps"})
    EXPECT_EQ(s1.numbers.at(k), s2.numbers.at(k)) << k;
  const auto bad = testing::Hils("sweep exec " + out + " --task 2 --tasks 2");
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
}

TEST(SweepCliTest, ASoftplcCaseRunsTheLoop) {
  const std::string d = Dir(), out = d + "/out";
  const auto r = testing::Hils("sweep " + Spec(d, "softplc", 20, "  sea.hs_m: [1.0]\n") +
                               " --out " + out + " -j1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string cd = CaseDir(out, "0000");
  EXPECT_TRUE(fs::exists(cd + "/softplc.json"));
  const sim::SummaryJson s = sim::ReadSummaryJson(cd + "/summary.json");
  EXPECT_EQ(s.metadata.at("controller"), "softplc");
  EXPECT_LT(s.numbers.at("depth_error_peak_m"), 0.10);
  EXPECT_THAT(Read(out + "/sweep.csv"), HasSubstr(",yes,done,"));
  // Rerun as a Slurm task would, from a working directory that looks like another checkout (its
  // own program and maps): the case runs the source tree's files, and records the same paths.
  const std::string ts = Read(cd + "/timeseries.csv");
  const std::string tree = d + "/tree";
  for (const char* f :
       {"iec_programs/ahc_main.st", "config/register_map.yaml", "config/softplc/ahc_io.yaml"}) {
    fs::create_directories(fs::path(tree + "/" + f).parent_path());
    fs::copy_file(std::string(HILS_SOURCE_DIR) + "/" + f, tree + "/" + f);
  }
  fs::remove_all(cd);
  const fs::path cwd = fs::current_path();
  fs::current_path(tree);
  const auto t = testing::Hils("sweep exec " + fs::absolute(out).string() + " --task 0 --tasks 1");
  fs::current_path(cwd);
  EXPECT_THAT(t.out, HasSubstr("0000 done")) << t.out;
  EXPECT_TRUE(Read(cd + "/timeseries.csv") == ts) << "timeseries.csv differs";
  EXPECT_EQ(sim::ReadSummaryJson(cd + "/summary.json").metadata.at("program"),
            fs::path(std::string(HILS_SOURCE_DIR) + "/iec_programs/ahc_main.st")
                .lexically_normal()
                .string());
}

TEST(SweepCliTest, UsageErrors) {
  const std::string d = Dir();
  EXPECT_EQ(testing::Hils("sweep").exit_code, 2);
  const auto no_out = testing::Hils("sweep " + Spec(d, "reference", 20, kFourCases));
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_THAT(no_out.out, HasSubstr("--out"));
  const auto bad = testing::Hils("sweep " + Spec(d, "reference", 20, "  sea.hs_m: [0.5, 42]\n") +
                                 " --out " + d + "/o");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.out, HasSubstr("spec.yaml:7: sea.hs_m: 42 is out of range"));
  EXPECT_FALSE(fs::exists(d + "/o/plan.json"));  // nothing written
  const auto st = testing::Hils("sweep status " + d);
  EXPECT_EQ(st.exit_code, 1);
  EXPECT_THAT(st.out, HasSubstr("is not a sweep folder"));
  const auto kpi = testing::Hils("sweep report " + d + "/none --kpi nope");
  EXPECT_EQ(kpi.exit_code, 2);
  // A bad --kpi is refused before anything runs.
  const auto run_kpi = testing::Hils("sweep " + d + "/spec.yaml --out " + d + "/k --kpi nope");
  EXPECT_EQ(run_kpi.exit_code, 2);
  EXPECT_THAT(run_kpi.out, HasSubstr("--kpi"));
  EXPECT_FALSE(fs::exists(d + "/k"));
}

TEST(SweepCliTest, InterruptLeavesNothingDoneThatDidNotFinish) {
  const std::string d = Dir(), out = d + "/out";
  const std::string spec = Spec(d, "reference", 20, kFourCases);
  // In the background; SIGINT once the first case is done.
  const std::string cmd = "sh -c '" + std::string(HILS_BIN) + " sweep " + spec + " --out " + out +
                          " -j1 >" + d + "/log 2>&1 & echo $! >" + d + "/pid; wait $!; echo $? >" +
                          d + "/rc' &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (ReadCaseStatus(CaseDir(out, "0000")).state != CaseState::kDone &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(ReadCaseStatus(CaseDir(out, "0000")).state, CaseState::kDone) << Read(d + "/log");
  kill(std::stoi(Read(d + "/pid")), SIGINT);
  while (!fs::exists(d + "/rc") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(std::stoi(Read(d + "/rc")), 130) << Read(d + "/log");
  size_t done = 0;
  for (const char* id : {"0000", "0001", "0002", "0003"}) {
    const CaseStatus s = ReadCaseStatus(CaseDir(out, id));
    EXPECT_NE(s.state, CaseState::kRunning) << id;
    if (s.state == CaseState::kDone) {
      ++done;
      const sim::SummaryJson j = sim::ReadSummaryJson(CaseDir(out, id) + "/summary.json");
      EXPECT_EQ(j.metadata.count("interrupted"), 0u) << id;
    } else if (s.state == CaseState::kFailed) {
      EXPECT_EQ(s.error, "interrupted") << id;
    }
  }
  EXPECT_LT(done, 4u) << Read(d + "/log");
  const auto r = testing::Hils("sweep " + spec + " --out " + out + " --resume");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(testing::Hils("sweep status " + out).out, HasSubstr("4 done, 0 failed"));
}

}  // namespace
}  // namespace hils::sweep
