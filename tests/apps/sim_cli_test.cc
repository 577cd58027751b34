// `hils sim` as a user runs it: bad scenarios fail with file:line and write nothing; Ctrl-C leaves
// complete results; the CSV follows the contract in docs/architecture.md.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/results/recorder.h"

namespace hils {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kScenarios = std::string(HILS_SOURCE_DIR) + "/config/scenarios/";

struct CliRun {
  int exit_code = -1;
  std::string err;
};

// Runs hils with `args`; with `interrupt_when`, sends SIGINT once that file exists (+0.3 s).
CliRun Hils(const std::vector<std::string>& args, const std::string& interrupt_when = "") {
  // Per process and run: ctest runs the tests of this file as parallel processes.
  static int runs = 0;
  const std::string err_path = testing::TempDir() + "/hils_stderr_" + std::to_string(getpid()) +
                               "_" + std::to_string(++runs) + ".txt";
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(err_path.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    std::vector<char*> argv{const_cast<char*>(HILS_BIN)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(HILS_BIN, argv.data());
    _exit(127);
  }
  if (!interrupt_when.empty()) {
    for (int i = 0; i < 600 && !fs::exists(interrupt_when); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(pid, SIGINT);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream f(err_path);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  f.close();
  fs::remove(err_path);
  return r;
}

TEST(SimCliTest, BadScenarioNamesFileLineKeyAndWritesNothing) {
  std::ifstream in(kScenarios + "case_1-3.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("height_m: 1.0"), 13, "height_m: -1");
  const std::string bad = testing::TempDir() + "/case_bad.yaml";
  std::ofstream(bad) << text;
  const std::string out = testing::TempDir() + "/bad_out";
  fs::remove_all(out);
  const CliRun r = Hils({"sim", "--scenario", bad, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("case_bad.yaml:"));
  EXPECT_THAT(r.err, HasSubstr(": sea.height_m: -1 is out of range"));
  EXPECT_FALSE(fs::exists(out)) << "no partial output";
}

TEST(SimCliTest, CtrlCLeavesCompleteResults) {
  const std::string out = testing::TempDir() + "/interrupted";
  fs::remove_all(out);
  const CliRun r = Hils({"sim", "--scenario", kScenarios + "case_1-4.yaml", "--out", out},
                        out + "/timeseries.csv");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const sim::Timeseries ts = sim::ReadTimeseriesCsv(out + "/timeseries.csv");
  ASSERT_GT(ts.rows.size(), 10u);
  for (const auto& row : ts.rows) ASSERT_EQ(row.size(), ts.columns.size());
  std::ifstream raw(out + "/timeseries.csv", std::ios::ate | std::ios::binary);
  raw.seekg(-1, std::ios::end);
  EXPECT_EQ(raw.get(), '\n') << "last row is complete";
  std::ifstream js(out + "/summary.json");
  std::stringstream s;
  s << js.rdbuf();
  EXPECT_THAT(s.str(), HasSubstr("\"interrupted\": \"true\""));
}

TEST(SimCliTest, CsvFollowsTheContract) {
  const std::string out = testing::TempDir() + "/calm_run";
  fs::remove_all(out);
  const CliRun r = Hils({"sim", "--scenario", kScenarios + "calm.yaml", "--duration", "2",
                         "--controller", "none", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const sim::Timeseries ts = sim::ReadTimeseriesCsv(out + "/timeseries.csv");
  EXPECT_EQ(ts.columns, sim::TimeseriesColumns());
  ASSERT_EQ(ts.rows.size(), 201u);  // t = 0, 0.01, ..., 2.00
  EXPECT_DOUBLE_EQ(ts.rows.back()[ts.Column("t_s")], 2.0);
  EXPECT_NEAR(ts.rows.back()[ts.Column("manifold_depth_m")], 197.1, 1e-5);
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

// A soft-PLC that never reached its plant is no success: exit 3 and a line that says so (it
// exited 0 before). Port 1 on loopback refuses at once.
TEST(SimCliTest, SoftplcThatNeverConnectsExitsNonZero) {
  const CliRun r =
      Hils({"softplc", "--program", std::string(HILS_SOURCE_DIR) + "/iec_programs/ahc_main.st",
            "--connect", "127.0.0.1:1", "--cycles", "20"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("never connected to 127.0.0.1:1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hils
