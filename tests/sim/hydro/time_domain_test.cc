// Frequency domain vs time domain (independent check): the Cummins model (A_inf, fitted
// radiation state space, exact ZOH, wave phasors) integrated in regular waves must settle to
// the amplitudes of the frequency-domain solve [-w^2 (M + A) + i w B + C] xi = X that
// `hils vessel rao` prints. Rule: heave, roll and pitch at 0/45/90/180 deg and T = 8/10/12 s;
// amplitudes from a Fourier projection over the last 10 periods of a 40-period run; compared
// when the RAO is >= 5 % of that mode's largest value over the cases; tolerance 3 %.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/hydro/rigid_vessel.h"

namespace hils::sim::hydro {
namespace {

constexpr double kPi = std::numbers::pi;

struct Case {
  double period_s, heading_deg;
  Vector6cd fd;
  std::complex<double> td[6];
};

std::complex<double> SteadyAmplitude(const RigidVesselParams& rp, double period_s, double dt,
                                     int mode, std::complex<double>* out) {
  RigidVesselState st = InitialRigidVesselState(rp);
  const int n = static_cast<int>(std::round(40 * period_s / dt));
  const int last = static_cast<int>(std::round(10 * period_s / dt));
  const double w = 2 * kPi / period_s;
  std::complex<double> acc[6] = {};
  for (int i = 0; i < n; ++i) {
    StepRigidVessel(rp, &st, dt);
    if (i >= n - last)
      for (int m = 0; m < 6; ++m) acc[m] += st.xi(m) * std::polar(1.0, -w * st.hydro.t_s);
  }
  for (int m = 0; m < 6; ++m) out[m] = 2.0 * acc[m] / static_cast<double>(last);
  return out[mode];
}

TEST(TimeDomain, SteadyStateMatchesFrequencyDomainRao) {
  const VesselConfig cfg;
  const auto db = BuildHydroDatabase(cfg);
  const FrequencyDomainMassModel hull = HullMassModel(*db);
  const RadiationModel fit = FitRadiation(*db, cfg.fit);
  std::vector<Case> cases;
  for (double period : {8.0, 10.0, 12.0}) {
    for (double heading : {0.0, 45.0, 90.0, 180.0}) {
      waves::SeaParams sp;
      sp.kind = waves::SeaKind::kRegular;
      sp.height_m = 2.0;  // unit amplitude
      sp.period_s = period;
      sp.heading_rad = heading * kPi / 180;
      const waves::Sea sea = waves::MakeSea(sp, 1);
      const double dt = 0.01;
      const VesselHydroParams hp = MakeVesselHydroParams(db, hull, sea, dt, cfg, &fit);
      const FrequencyDomainMassModel fdm = FrequencyDomainModel(hp, hull);
      const RigidVesselParams rp = MakeRigidVesselParams(hp, hull);
      Case c{period, heading, SolveRao(*db, fdm, 2 * kPi / period, sp.heading_rad), {}};
      SteadyAmplitude(rp, period, dt, 2, c.td);
      cases.push_back(c);
    }
  }
  for (int mode : {2, 3, 4}) {
    double max_fd = 0.0;
    for (const auto& c : cases) max_fd = std::max(max_fd, std::abs(c.fd(mode)));
    int compared = 0;
    for (const auto& c : cases) {
      if (std::abs(c.fd(mode)) < 0.05 * max_fd) continue;
      ++compared;
      const double err =
          std::abs(std::abs(c.td[mode]) - std::abs(c.fd(mode))) / std::abs(c.fd(mode));
      EXPECT_LT(err, 0.03) << "mode " << mode + 1 << " T " << c.period_s << " beta "
                           << c.heading_deg;
      std::printf("mode %d T %4.1f beta %5.1f  |xi| fd %.4f td %.4f  err %.2f %%\n", mode + 1,
                  c.period_s, c.heading_deg, std::abs(c.fd(mode)), std::abs(c.td[mode]), 100 * err);
    }
    EXPECT_GE(compared, 6) << "mode " << mode + 1;
  }
}

TEST(TimeDomain, PlantStepOfOneMillisecond) {
  // Same check at the plant's 1 ms step, beam seas at the paper's T = 10 s.
  const VesselConfig cfg;
  const auto db = BuildHydroDatabase(cfg);
  const FrequencyDomainMassModel hull = HullMassModel(*db);
  waves::SeaParams sp;
  sp.kind = waves::SeaKind::kRegular;
  sp.height_m = 1.0;
  sp.period_s = 10.0;
  sp.heading_rad = 0.5 * kPi;
  const VesselHydroParams hp = MakeVesselHydroParams(db, hull, waves::MakeSea(sp, 1), 1e-3, cfg);
  const RigidVesselParams rp = MakeRigidVesselParams(hp, hull);
  std::complex<double> td[6];
  SteadyAmplitude(rp, 10.0, 1e-3, 3, td);
  const Vector6cd fd =
      0.5 * SolveRao(*db, FrequencyDomainModel(hp, hull), 2 * kPi / 10, sp.heading_rad);
  for (int mode : {2, 3})
    EXPECT_NEAR(std::abs(td[mode]), std::abs(fd(mode)), 0.03 * std::abs(fd(mode)));
}

TEST(TimeDomain, CalmWaterStaysAtRest) {
  const VesselConfig cfg;
  const auto db = BuildHydroDatabase(cfg);
  const FrequencyDomainMassModel hull = HullMassModel(*db);
  const VesselHydroParams hp = MakeVesselHydroParams(db, hull, waves::Sea{}, 0.01, cfg);
  const RigidVesselParams rp = MakeRigidVesselParams(hp, hull);
  RigidVesselState st = InitialRigidVesselState(rp);
  for (int i = 0; i < 10000; ++i) StepRigidVessel(rp, &st, 0.01);
  EXPECT_EQ(st.xi.norm(), 0.0);
  EXPECT_EQ(WaveElevationAtOrigin(hp, st.hydro), 0.0);
  // The design displacement balances the hull mass; buoyancy = rho g V.
  EXPECT_NEAR(hp.displacement_mass_kg, hull.mass_kg, 1e-6 * hull.mass_kg);
  EXPECT_NEAR(hp.buoyancy_N, hp.displacement_mass_kg * db->gravity_mps2, 1e-6 * hp.buoyancy_N);
}

TEST(TimeDomain, FreeDecayRollPeriodMatchesNaturalPeriod) {
  // Free roll decay from 5 deg: zero crossings give the damped natural period, which must
  // match 2 pi / w_n from (M44 + A44(w_n)) / C44 within 5 % (5 % critical damping).
  const VesselConfig cfg;
  const auto db = BuildHydroDatabase(cfg);
  const FrequencyDomainMassModel hull = HullMassModel(*db);
  const VesselHydroParams hp = MakeVesselHydroParams(db, hull, waves::Sea{}, 0.005, cfg);
  const RigidVesselParams rp = MakeRigidVesselParams(hp, hull);
  RigidVesselState st = InitialRigidVesselState(rp);
  st.xi(3) = 5.0 * kPi / 180;
  std::vector<double> crossings;
  double prev = st.xi(3);
  for (int i = 0; i < 20000 && crossings.size() < 5; ++i) {
    StepRigidVessel(rp, &st, 0.005);
    if (prev > 0 && st.xi(3) <= 0) crossings.push_back(st.hydro.t_s);
    prev = st.xi(3);
  }
  ASSERT_GE(crossings.size(), 3u);
  const double t_decay = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  EXPECT_NEAR(t_decay, NaturalPeriod(*db, hull, 3), 0.05 * t_decay);
}

}  // namespace
}  // namespace hils::sim::hydro

namespace hils::sim::hydro {
namespace {

TEST(TimeDomain, PhasorWaveElevationEqualsDirectSum) {
  // Recurrence + re-sync + 10 ms multi-rate interpolation vs the direct cosine sum of the sea.
  const VesselConfig cfg;
  const auto db = BuildHydroDatabase(cfg);
  const FrequencyDomainMassModel hull = HullMassModel(*db);
  waves::SeaParams sp;
  sp.kind = waves::SeaKind::kJonswap;
  sp.hs_m = 1.0;
  sp.tp_s = 10.0;
  sp.heading_rad = 0.5 * kPi;
  sp.n_components = 150;
  sp.ramp_s = 20.0;
  const waves::Sea sea = waves::MakeSea(sp, 3);
  RadiationModel none;
  const VesselHydroParams hp = MakeVesselHydroParams(db, hull, sea, 1e-3, cfg, &none);
  VesselHydroState s = InitialVesselHydroState(hp);
  double worst = 0.0;
  for (int i = 0; i < 600000; ++i) {
    if (i % 997 == 0) {
      worst = std::max(worst,
                       std::abs(WaveElevationAtOrigin(hp, s) - waves::Elevation(sea, 0, 0, s.t_s)));
    }
    StepInPlace(hp, &s, Vector6d::Zero(), 1e-3);
  }
  EXPECT_LT(worst, 1e-3 * sp.hs_m);
  // A step of another length re-brackets exactly.
  StepInPlace(hp, &s, Vector6d::Zero(), 0.0123);
  EXPECT_NEAR(WaveElevationAtOrigin(hp, s), waves::Elevation(sea, 0, 0, s.t_s), 1e-3 * sp.hs_m);
}

}  // namespace
}  // namespace hils::sim::hydro

#include <gmock/gmock.h>

#include "config/loader/config_node.h"

namespace hils::sim::hydro {
namespace {

TEST(VesselConfig, LoadsKeysAndRejectsUnknownOnes) {
  const auto n = config::Node::LoadString(
      "source: builtin_osv\ndraft_m: 5.8\nkg_m: 6.2\nroll_damping_ratio: 0.08\n"
      "station_keeping_period_s: 120\n",
      "case.yaml");
  const VesselConfig c = LoadVesselConfig(n);
  EXPECT_EQ(c.source, VesselConfig::Source::kBuiltinOsv);
  EXPECT_DOUBLE_EQ(c.osv.draft_m, 5.8);
  EXPECT_DOUBLE_EQ(c.osv.kg_m, 6.2);
  EXPECT_DOUBLE_EQ(c.roll_damping_ratio, 0.08);
  EXPECT_DOUBLE_EQ(c.station_keeping_period_s, 120.0);
  const auto bad = config::Node::LoadString("source: builtin_osv\ndraft: 6\n", "case.yaml");
  try {
    LoadVesselConfig(bad);
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("case.yaml:2"));
  }
  const auto range = config::Node::LoadString("draft_m: 9.5\n", "case.yaml");
  EXPECT_THROW(LoadVesselConfig(range), config::ConfigError);
  const auto wamit =
      config::Node::LoadString("source: wamit\nwamit_base: fpso/fpso\n", "/a/b/case.yaml");
  EXPECT_EQ(LoadVesselConfig(wamit).wamit_base, "/a/b/fpso/fpso");
}

}  // namespace
}  // namespace hils::sim::hydro
