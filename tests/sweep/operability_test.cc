// Operability against hand-computed cases: the criteria on one case's KPIs, sea states across
// seeds (operable only when every seed ran and meets every criterion), the limiting Hs.
#include "sweep/operability.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sweep/sweep_report.h"

namespace hils::sweep {
namespace {

using ::testing::ElementsAre;

Criteria IssueCriteria() {
  Criteria c;
  c.depth_error_peak_m = 0.10;
  c.rope_slack = false;
  c.tension_max_kN = 3000;
  return c;
}

CaseKpis Kpis(double depth_peak_m, double tension_kN, double slack_events) {
  CaseKpis k = NoKpis();
  k.depth_error_peak_m = depth_peak_m;
  k.rope_tension_peak_kN = tension_kN;
  k.rope_slack_events = slack_events;
  return k;
}

TEST(OperabilityTest, EachCriterionOnItsKpi) {
  const Criteria c = IssueCriteria();
  EXPECT_TRUE(MissedCriteria(c, Kpis(0.10, 3000, 0)).empty());  // bounds are inclusive
  EXPECT_THAT(MissedCriteria(c, Kpis(0.1001, 2000, 0)),
              ElementsAre("depth_error_peak_m: depth_error_peak_m 0.1001 > 0.1"));
  EXPECT_THAT(MissedCriteria(c, Kpis(0.05, 3000.5, 2)),
              ElementsAre("tension_max_kN: rope_tension_peak_kN 3000.5 > 3000",
                          "rope_slack: 2 slack events"));
  // Not evaluated fails; an unstated criterion is not checked.
  EXPECT_EQ(MissedCriteria(c, NoKpis()).size(), 3u);
  Criteria slack_ok;
  slack_ok.rope_slack = true;
  EXPECT_TRUE(MissedCriteria(slack_ok, Kpis(5.0, 9000, 4)).empty());
}

// Two sea states (hs 1 and 2 at tp 8) x two seeds, from hand-made records.
Plan TwoByTwo() {
  Plan p;
  p.vary = {"sea.hs_m", "sea.tp_s", "seed"};
  const double hs[] = {1, 1, 2, 2};
  for (size_t i = 0; i < 4; ++i) {
    PlanCase c;
    c.id = CaseId(i, 4);
    c.index = i;
    config::JsonValue v;
    v.kind = config::JsonValue::Kind::kNumber;
    v.number = hs[i];
    c.values.emplace_back("sea.hs_m", v);
    v.number = 8;
    c.values.emplace_back("sea.tp_s", v);
    v.number = static_cast<double>(i % 2 + 1);
    c.values.emplace_back("seed", v);
    p.cases.push_back(c);
  }
  return p;
}

CaseRecord Done(double depth_peak_m) {
  CaseRecord r;
  r.state = CaseState::kDone;
  r.kpis = Kpis(depth_peak_m, 1500, 0);
  r.missed = MissedCriteria(IssueCriteria(), r.kpis);
  return r;
}

TEST(OperabilityTest, SeaStateIsOperableWhenEverySeedMeetsEveryCriterion) {
  const Plan p = TwoByTwo();
  std::vector<CaseRecord> r = {Done(0.02), Done(0.06), Done(0.08), Done(0.14)};
  std::vector<SeaState> s = GroupSeaStates(p, r);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_THAT(s[0].values, ElementsAre(std::pair<std::string, std::string>("sea.hs_m", "1"),
                                       std::pair<std::string, std::string>("sea.tp_s", "8")));
  EXPECT_EQ(s[0].verdict, Verdict::kOperable);
  EXPECT_DOUBLE_EQ(s[0].stats["depth_error_peak_m"].mean, 0.04);
  EXPECT_DOUBLE_EQ(s[0].stats["depth_error_peak_m"].max, 0.06);
  EXPECT_EQ(s[1].verdict, Verdict::kNotOperable);  // seed 2 misses 0.10
  EXPECT_DOUBLE_EQ(s[1].stats["depth_error_peak_m"].mean, 0.11);
  EXPECT_EQ(s[1].meeting, 1u);

  bool unknown = true;
  EXPECT_EQ(LimitingValue({&s[1], &s[0]}, "sea.hs_m", &unknown), 1.0);
  EXPECT_FALSE(unknown);

  // A failed seed leaves the state unknown (its mean is over the seed that ran); the limit stops
  // there and says so.
  r[1].state = CaseState::kFailed;
  r[1].missed.clear();
  s = GroupSeaStates(p, r);
  EXPECT_EQ(s[0].verdict, Verdict::kUnknown);
  EXPECT_EQ(s[0].stats["depth_error_peak_m"].n, 1u);
  EXPECT_FALSE(LimitingValue({&s[0], &s[1]}, "sea.hs_m", &unknown));
  EXPECT_TRUE(unknown);
  // A seed that ran and misses makes the state not operable even with another not run.
  r[2] = CaseRecord{};
  r[3] = Done(0.5);
  s = GroupSeaStates(p, r);
  EXPECT_EQ(s[1].verdict, Verdict::kNotOperable);
}

TEST(OperabilityTest, LimitIsTheHighestHsWithEveryLowerOneOperable) {
  // hs 1, 2, 3, 4 at one tp: operable, operable, not, operable -> the limit is 2, not 4.
  Plan p;
  p.vary = {"sea.hs_m"};
  std::vector<CaseRecord> r;
  const double depth[] = {0.01, 0.05, 0.2, 0.03};
  for (size_t i = 0; i < 4; ++i) {
    PlanCase c;
    c.id = CaseId(i, 4);
    config::JsonValue v;
    v.kind = config::JsonValue::Kind::kNumber;
    v.number = static_cast<double>(i + 1);
    c.values.emplace_back("sea.hs_m", v);
    p.cases.push_back(c);
    r.push_back(Done(depth[i]));
  }
  const std::vector<SeaState> s = GroupSeaStates(p, r);
  bool unknown = false;
  EXPECT_EQ(LimitingValue({&s[3], &s[2], &s[1], &s[0]}, "sea.hs_m", &unknown), 2.0);
  r[0] = Done(0.3);
  const std::vector<SeaState> none = GroupSeaStates(p, r);
  EXPECT_FALSE(LimitingValue({&none[0], &none[1]}, "sea.hs_m", &unknown));
  EXPECT_FALSE(unknown);
}

TEST(OperabilityTest, LayoutTakesHsAndTpAndPanelsTheRest) {
  const Layout l = ChooseLayout({"sea.heading_deg", "sea.tp_s", "sea.hs_m", "seed"});
  EXPECT_EQ(l.y_key, "sea.hs_m");
  EXPECT_EQ(l.x_key, "sea.tp_s");
  EXPECT_THAT(l.panel_keys, ElementsAre("sea.heading_deg"));
  const Layout one = ChooseLayout({"rope.ea_MN", "seed"});
  EXPECT_EQ(one.y_key, "rope.ea_MN");
  EXPECT_EQ(one.x_key, "");
}

}  // namespace
}  // namespace hils::sweep
