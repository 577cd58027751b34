// The sweep spec: its own keys' errors at file:line, the scenario keys refused by the scenario
// loader at the spec's line, the grid's order and ids, a case's scenario.
#include "sweep/spec.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/loader/config_node.h"

namespace hils::sweep {
namespace {

using ::testing::HasSubstr;

const std::string kBase = std::string(HILS_SOURCE_DIR) + "/config/scenarios/case_1-4.yaml";

// Writes `body` under a header naming the base scenario (lines 1-4), returns the spec's path.
std::string Spec(const std::string& body) {
  const std::string dir = ::testing::TempDir() + "/spec_test_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string path =
      dir + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml";
  std::ofstream(path) << "base: " << kBase
                      << "\ncontroller: reference\nduration_s: 30\nset: {evaluation.start_s: 10}\n"
                      << body;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    ExpandAndCheck(LoadSweepSpec(path));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepSpecTest, ReadsTheIssuesExample) {
  const SweepSpec s = LoadSweepSpec(
      Spec("vary:\n  sea.hs_m: [0.5, 1.0, 1.5]\n  sea.tp_s: [6, 8]\n  seed: [1, 2]\ncriteria:\n"
           "  depth_error_peak_m: 0.10\n  rope_slack: false\n  tension_max_kN: 3000\n"));
  EXPECT_EQ(s.base, std::filesystem::weakly_canonical(kBase).string());
  EXPECT_EQ(s.controller, "reference");
  EXPECT_EQ(s.duration_s, 30.0);
  ASSERT_EQ(s.vary.size(), 3u);
  EXPECT_EQ(s.vary[0].key, "sea.hs_m");
  EXPECT_EQ(s.vary[0].line, 6);
  EXPECT_EQ(s.vary[1].values[1].json, "8");
  EXPECT_EQ(*s.criteria.depth_error_peak_m, 0.10);
  EXPECT_FALSE(*s.criteria.rope_slack);
  EXPECT_EQ(*s.criteria.tension_max_kN, 3000.0);
  EXPECT_FALSE(s.criteria.velocity_error_peak_mps);
}

TEST(SweepSpecTest, UnknownScenarioKeyIsRefusedAtTheSpecsLine) {
  const std::string p = Spec("vary:\n  sea.hs_mm: [0.5]\ncriteria: {}\n");
  EXPECT_EQ(ErrorOf(p), p + ":6: sea.hs_mm: unknown key");
}

TEST(SweepSpecTest, BadValueIsRefusedAtItsOwnLine) {
  const std::string p = Spec("vary:\n  sea.hs_m:\n    - 0.5\n    - abc\ncriteria: {}\n");
  EXPECT_EQ(ErrorOf(p), p + ":8: sea.hs_m: expected a number, got \"abc\"");
  const std::string r = Spec("vary:\n  sea.hs_m: [0.5, 99]\ncriteria: {}\n");
  EXPECT_THAT(ErrorOf(r), HasSubstr(r + ":6: sea.hs_m: 99 is out of range"));
}

TEST(SweepSpecTest, EmptyListAndEmptyGridAreRefused) {
  const std::string p = Spec("vary:\n  sea.hs_m: []\ncriteria: {}\n");
  EXPECT_EQ(ErrorOf(p), p + ":6: vary.sea.hs_m: empty list: give at least one value");
  const std::string g = Spec("vary: {}\ncriteria: {}\n");
  EXPECT_THAT(ErrorOf(g), HasSubstr(g + ":5: vary: an empty grid"));
  const std::string d = Spec("vary:\n  seed: [1, 1]\ncriteria: {}\n");
  EXPECT_EQ(ErrorOf(d), d + ":6: vary.seed: 1 is listed twice");
}

TEST(SweepSpecTest, UnknownCriterionNamesTheKnownOnes) {
  const std::string p = Spec("vary:\n  seed: [1]\ncriteria:\n  depth_peak: 0.1\n");
  EXPECT_EQ(ErrorOf(p),
            p + ":8: criteria.depth_peak: unknown key: the criteria are depth_error_peak_m, "
                "velocity_error_peak_mps, tension_max_kN, rope_slack");
  const std::string b = Spec("vary:\n  seed: [1]\ncriteria: {rope_slack: maybe}\n");
  EXPECT_THAT(ErrorOf(b), HasSubstr(b + ":7: criteria.rope_slack: expected true or false"));
}

TEST(SweepSpecTest, TheSpecsOwnKeysAreChecked) {
  EXPECT_THAT(ErrorOf(Spec("vary:\n  seed: [1]\ncriteria: {}\ntypo: 1\n")),
              HasSubstr(":8: typo: unknown key"));
  EXPECT_THAT(ErrorOf(Spec("vary:\n  name: [a]\ncriteria: {}\n")),
              HasSubstr(":6: vary.name: the sweep names each case"));
  // duration_s is the spec's: varying it too is a key given twice.
  EXPECT_THAT(ErrorOf(Spec("vary:\n  duration_s: [20]\ncriteria: {}\n")),
              HasSubstr(":6: duration_s: given twice (first on line 3)"));
  EXPECT_THAT(ErrorOf(Spec("vary:\n  seed: [1]\n")), HasSubstr("criteria: missing section"));
}

TEST(SweepSpecTest, GridIsRowMajorTheLastKeyFastest) {
  const SweepSpec s = LoadSweepSpec(Spec(
      "vary:\n  sea.hs_m: [0.5, 1.0]\n  sea.tp_s: [6, 8, 10]\n  seed: [1, 2]\ncriteria: {}\n"));
  const std::vector<SweepCase> g = ExpandGrid(s);
  ASSERT_EQ(g.size(), 12u);
  EXPECT_EQ(g[0].id, "0000");
  EXPECT_EQ(g[7].id, "0007");
  EXPECT_EQ(g[7].choice, (std::vector<size_t>{1, 0, 1}));  // hs 1.0, tp 6, seed 2
  EXPECT_EQ(g[11].choice, (std::vector<size_t>{1, 2, 1}));
  EXPECT_EQ(CaseId(7, 12), "0007");
  EXPECT_EQ(CaseId(12345, 20000), "12345");
}

TEST(SweepSpecTest, CaseScenarioTakesTheValuesAndKeepsTheRest) {
  const SweepSpec s =
      LoadSweepSpec(Spec("vary:\n  sea.hs_m: [0.5, 2.5]\n  sea.heading_deg: [0, 135]\n  seed: [7]\n"
                         "criteria: {}\n"));
  const std::vector<SweepCase> g = ExpandGrid(s);
  const sim::Scenario sc = CaseScenario(s, g[3]);
  EXPECT_EQ(sc.sea.hs_m, 2.5);
  EXPECT_NEAR(sc.sea.heading_rad, 135.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_EQ(sc.duration_s, 30.0);
  EXPECT_EQ(sc.evaluation_start_s, 10.0);
  EXPECT_EQ(sc.sea.tp_s, 10.0);  // the base's
  EXPECT_EQ(sc.name, "CaseScenarioTakesTheValuesAndKeepsTheRest_0003");
  EXPECT_TRUE(sc.code_defaults.empty());
}

}  // namespace
}  // namespace hils::sweep
