// The plant's scene (what the web view draws) against the crane's closed-form geometry and the
// plant's own signals.
#include <cmath>

#include <gtest/gtest.h>

#include "sim/crane/crane.h"
#include "sim/plant.h"
#include "sim/waves/sea.h"

namespace hils::sim {
namespace {

using Eigen::Vector3d;

std::string ScenarioPath(const std::string& name) {
  return std::string(HILS_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

Vector3d V(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// At rest the points are the crane's vessel-frame geometry: pedestal on deck, arms at their
// locked elevations, the tip where TipInVesselFrame puts it, the manifold below it.
TEST(SceneTest, AtRestPointsAreTheCraneGeometry) {
  const Scenario sc = LoadScenario(ScenarioPath("calm"));
  Plant plant(sc);
  SceneFrame f;
  ASSERT_TRUE(plant.SampleScene(&f));
  const crane::CraneParams& c = sc.crane;
  for (double v : f.vessel_pose) EXPECT_NEAR(v, 0.0, 1e-12);
  EXPECT_NEAR((V(f.crane_points[0]) - c.p_OP).norm(), 0.0, 1e-9);
  EXPECT_NEAR((V(f.crane_points[1]) - c.p_OP - Vector3d(0, 0, c.pedestal_height_m)).norm(), 0.0,
              1e-9);
  const Vector3d foot = V(f.crane_points[2]), knuckle = V(f.crane_points[3]),
                 tip = V(f.crane_points[4]);
  EXPECT_NEAR((knuckle - foot).norm(), c.lower.length_m, 1e-9);
  EXPECT_NEAR((tip - knuckle).norm(), c.upper.length_m, 1e-9);
  const auto elevation = [](const Vector3d& d) { return std::atan2(d.z(), d.head<2>().norm()); };
  EXPECT_NEAR(elevation(knuckle - foot), c.lower.elevation_rad, 1e-9);
  EXPECT_NEAR(elevation(tip - knuckle), c.upper.elevation_rad, 1e-9);
  EXPECT_NEAR((tip - crane::TipInVesselFrame(c)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(f.manifold[0], tip.x(), 1e-9);
  EXPECT_NEAR(f.manifold[1], tip.y(), 1e-9);
  EXPECT_NEAR(f.manifold[2], -sc.operation.target_depth_m, 1e-9);

  const SceneInfo* info = plant.scene_info();
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->hull_length_m, sc.vessel.osv.length_m);
  EXPECT_EQ(info->manifold_height_m, sc.manifold.height_m);
  EXPECT_TRUE(info->sea.components.empty());  // calm
}

// In beam seas the scene moves with the plant: its tip, hull pose and manifold agree with the
// signals the registers carry, and the arms stay rigid.
TEST(SceneTest, MovingSceneAgreesWithSignals) {
  const Scenario sc = LoadScenario(ScenarioPath("case_1-3"));
  Plant plant(sc);
  SceneFrame rest;
  ASSERT_TRUE(plant.SampleScene(&rest));
  PlantCommand cmd;
  cmd.brake = true;
  cmd.target_depth_m = sc.operation.target_depth_m;
  double max_roll = 0.0;
  for (int k = 1; k <= 40'000; ++k) {  // 40 s, sampled inside and at the end of DEL intervals
    plant.Step(cmd);
    if (k % 997 != 0 && k % 1000 != 0) continue;
    SceneFrame f;
    ASSERT_TRUE(plant.SampleScene(&f));
    const SignalFrame& s = plant.truth();
    EXPECT_DOUBLE_EQ(f.t_s, At(s, Signal::kSimTime));
    EXPECT_NEAR(f.crane_points[4][2] - rest.crane_points[4][2], At(s, Signal::kTipHeave), 1e-9);
    EXPECT_NEAR(f.vessel_pose[2], At(s, Signal::kVesselHeave), 1e-6);
    // Euler angles against the small-rotation xi: equal to second order in the angles.
    EXPECT_NEAR(f.vessel_pose[3], At(s, Signal::kVesselRoll), 2e-3);
    EXPECT_NEAR(f.vessel_pose[4], At(s, Signal::kVesselPitch), 2e-3);
    EXPECT_NEAR(-f.manifold[2], At(s, Signal::kManifoldDepth), 1e-12);
    const Vector3d foot = V(f.crane_points[2]), knuckle = V(f.crane_points[3]),
                   tip = V(f.crane_points[4]);
    EXPECT_NEAR((knuckle - foot).norm(), sc.crane.lower.length_m, 1e-6);
    EXPECT_NEAR((tip - knuckle).norm(), sc.crane.upper.length_m, 1e-6);
    max_roll = std::max(max_roll, std::abs(f.vessel_pose[3]));
  }
  EXPECT_GT(max_roll, 0.01);  // it does roll in beam seas

  // The scene's sea is the plant's sea: same components, same elevation at O.
  const SceneInfo* info = plant.scene_info();
  ASSERT_NE(info, nullptr);
  const waves::Sea sea = waves::MakeSea(sc.sea, sc.seed);
  ASSERT_EQ(info->sea.components.size(), sea.components.size());
  EXPECT_NEAR(waves::Elevation(info->sea, 0, 0, 40.0), At(plant.truth(), Signal::kWaveElevation),
              1e-3);
}

}  // namespace
}  // namespace hils::sim
