// Scenario files: every shipped one loads; bad input names file, line and key.
#include "sim/scenario.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hils::sim {
namespace {

using ::testing::HasSubstr;

const std::string kDir = std::string(HILS_SOURCE_DIR) + "/config/scenarios/";

TEST(ScenarioTest, AllShippedScenariosLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 10);
}

TEST(ScenarioTest, PaperCasesMatchTables2And3) {
  for (const char* c : {"1-1", "1-2", "1-3", "1-4", "2-1", "2-2", "2-3", "2-4"}) {
    const Scenario s = LoadScenario(kDir + "case_" + std::string(c) + ".yaml");
    const bool irregular = c[2] == '4';
    EXPECT_EQ(s.sea.kind, irregular ? waves::SeaKind::kJonswap : waves::SeaKind::kRegular) << c;
    EXPECT_DOUBLE_EQ(irregular ? s.sea.hs_m : s.sea.height_m, 1.0) << c;
    EXPECT_DOUBLE_EQ(irregular ? s.sea.tp_s : s.sea.period_s, 10.0) << c;
    const double heading_deg[] = {0, 45, 90, 90};
    EXPECT_NEAR(s.sea.heading_rad, heading_deg[c[2] - '1'] * M_PI / 180, 1e-12) << c;
    EXPECT_DOUBLE_EQ(s.operation.target_depth_m, 197.1);
    EXPECT_DOUBLE_EQ(s.operation.lowering_speed_mps, c[0] == '2' ? 0.1 : 0.0);
    EXPECT_DOUBLE_EQ(s.manifold.mass_kg, 175e3);
    EXPECT_DOUBLE_EQ(s.manifold.added_mass_z_kg, 206e3);
    EXPECT_DOUBLE_EQ(s.duration_s, 600.0);
  }
  const Scenario dnv = LoadScenario(kDir + "case_1-3_dnv.yaml");
  EXPECT_GT(dnv.manifold.added_mass_z_kg, 2.0e6);
}

std::string ErrorFor(const std::string& from, const std::string& to) {
  std::ifstream in(kDir + "case_1-3.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  const std::string path = testing::TempDir() + "/bad_case.yaml";
  std::ofstream(path) << text;
  try {
    LoadScenario(path);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

int LineOf(const std::string& needle) {
  std::ifstream in(kDir + "case_1-3.yaml");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find(needle) != std::string::npos) return n;
  }
  return -1;
}

TEST(ScenarioTest, NonNumberNamesFileLineAndKey) {
  const int line = LineOf("heading_deg: 90");
  EXPECT_THAT(ErrorFor("heading_deg: 90", "heading_deg: abc"),
              HasSubstr("bad_case.yaml:" + std::to_string(line) +
                        ": sea.heading_deg: expected a number, got \"abc\""));
}

TEST(ScenarioTest, UnknownKeyOutOfRangeAndMissingValue) {
  EXPECT_THAT(ErrorFor("  period_s: 10.0", "  period_s: 10.0\n  perod_s: 9"),
              HasSubstr("sea.perod_s: unknown key"));
  EXPECT_THAT(ErrorFor("step_s: 0.001", "step_s: 5"), HasSubstr("step_s: 5 is out of range"));
  EXPECT_THAT(ErrorFor("  target_depth_m: 197.1", "  target_depth_m:"),
              HasSubstr("operation.target_depth_m: missing value"));
}

// g and rho live in one section, and every model gets that one value; the per-model keys they
// used to be are refused with where they went.
TEST(ScenarioTest, PhysicalConstantsComeFromTheEnvironmentSectionOnly) {
  const Scenario sc = LoadScenario(kDir + "case_1-3.yaml");
  EXPECT_EQ(sc.environment.gravity_mps2, 9.81);
  EXPECT_EQ(sc.environment.water_density_kg_m3, 1025.0);
  for (double g : {sc.sea.gravity_mps2, sc.crane.gravity_mps2, sc.manifold.gravity_mps2,
                   sc.vessel.osv.gravity_mps2}) {
    EXPECT_EQ(g, sc.environment.gravity_mps2);
  }
  for (double rho : {sc.vessel.water_density_kg_m3, sc.vessel.osv.water_density_kg_m3,
                     sc.manifold.water_density_kg_m3}) {
    EXPECT_EQ(rho, sc.environment.water_density_kg_m3);
  }
  EXPECT_THAT(ErrorFor("  source: builtin_osv", "  source: builtin_osv\n  rho_kg_m3: 1025.0"),
              HasSubstr("vessel.rho_kg_m3: moved to environment.water_density_kg_m3"));
  EXPECT_THAT(ErrorFor("  kind: regular", "  kind: regular\n  gravity_m_s2: 9.81"),
              HasSubstr("sea.gravity_m_s2: moved to environment.gravity_mps2"));
  EXPECT_THAT(ErrorFor("  water_density_kg_m3: 1025.0", "  water_density_kg_m3: 1100.0"),
              HasSubstr("environment.water_density_kg_m3: 1100 is out of range"));
}

}  // namespace
}  // namespace hils::sim
