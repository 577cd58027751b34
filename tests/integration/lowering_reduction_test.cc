// Closed loop through Modbus in lockstep at 10 ms while lowering at 0.1 m/s (cases 2-1..2-4),
// default (AHC) mode (2-4, irregular, is in irregular_reduction_test.cc): lowering-velocity error
// reduction >= 95 % (issue 4), peak |manifold_velocity
// - lowering_speed| over the evaluation window, against the same case with controller none (the
// winch pays out at the lowering speed under its own drive speed loop, blind to the heave).
// Durations and their caveat as in heave_reduction_test.cc: settle 100 s, then a 60 s window.
#include <gtest/gtest.h>

#include "integration/hil_case.h"

namespace hils {
namespace {

struct Case {
  const char* name;
  double duration_s;
};

class LoweringReduction : public ::testing::TestWithParam<Case> {};

TEST_P(LoweringReduction, VelocityErrorReducedBy95Percent) {
  const Case c = GetParam();
  const sim::Scenario sc = testing::LoadCase(c.name, c.duration_s, 100.0);
  ASSERT_GT(sc.operation.lowering_speed_mps, 0.0);
  const sim::RunSummary base = testing::RunUncontrolled(sc);
  const testing::HilKpis ctrl = testing::RunHil(sc, /*mode ahc*/ 0, testing::TempDir(c.name));
  ASSERT_FALSE(ctrl.plc.stopped) << ctrl.plc.fault;
  ASSERT_GT(base.velocity_error_mps.peak(), 0.01);
  const double reduction = 100.0 * (1.0 - ctrl.velocity_peak_mps / base.velocity_error_mps.peak());
  std::printf("%s: uncontrolled velocity-error peak %.4f m/s, AHC %.4f m/s, reduction %.2f %%\n",
              c.name, base.velocity_error_mps.peak(), ctrl.velocity_peak_mps, reduction);
  EXPECT_GE(reduction, 95.0);
}

INSTANTIATE_TEST_SUITE_P(Paper, LoweringReduction,
                         ::testing::Values(Case{"case_2-1", 160}, Case{"case_2-2", 160},
                                           Case{"case_2-3", 160}),
                         testing::CaseParamName());

}  // namespace
}  // namespace hils
