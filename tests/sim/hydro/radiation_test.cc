// Cummins kernel and its state-space fit against closed forms, and the fit quality on the
// built-in OSV (reported: eps_K on the data band, eps_t over 20 periods of the peak).
#include "sim/hydro/radiation.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/hydro/strip_theory.h"

namespace hils::sim::hydro {
namespace {

// A database whose K_33(s) = k s / (s^2 + 2 z w0 s + w0^2) exactly: B = Re K, A - A_inf = Im K / w.
HydroDatabase RationalDatabase(double k, double z, double w0) {
  HydroDatabase db;
  db.a_inf(2, 2) = 1.0;
  for (int n = 1; n <= 400; ++n) {
    const double w = 0.02 * n;
    const std::complex<double> s(0.0, w);
    const std::complex<double> kk = k * s / (s * s + 2 * z * w0 * s + w0 * w0);
    Matrix6d a = Matrix6d::Zero(), b = Matrix6d::Zero();
    a(2, 2) = 1.0 + kk.imag() / w;
    b(2, 2) = kk.real();
    db.omega_rad_s.push_back(w);
    db.added_mass.push_back(a);
    db.damping.push_back(b);
  }
  return db;
}

TEST(Radiation, KernelIsCosineTransformOfDamping) {
  const double k = 2.0, z = 0.3, w0 = 1.0;
  const HydroDatabase db = RationalDatabase(k, z, w0);
  // Impulse response of k s / (s^2 + 2 z w0 s + w0^2): k e^{-z w0 t} (cos wd t - z w0/wd sin wd t).
  const double wd = w0 * std::sqrt(1 - z * z);
  for (double t : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    const double exact =
        k * std::exp(-z * w0 * t) * (std::cos(wd * t) - z * w0 / wd * std::sin(wd * t));
    EXPECT_NEAR(RetardationKernel(db, 2, 2, t), exact, 0.01 * k) << t;
  }
  // The fit recovers the second-order system (the data band reaches 8 w0).
  RadiationFitOptions opt;
  opt.omega_max_rad_s = 10.0;
  const RadiationModel m = FitRadiation(db, opt);
  ASSERT_EQ(m.pairs.size(), 1u);
  EXPECT_LT(m.pairs[0].error_freq, 1e-3);
  for (double t : {0.0, 1.0, 3.0}) {
    const double exact =
        k * std::exp(-z * w0 * t) * (std::cos(wd * t) - z * w0 / wd * std::sin(wd * t));
    EXPECT_NEAR(PairImpulse(m.pairs[0], t), exact, 1e-2 * k);
  }
}

TEST(Radiation, ExactDiscretisationMatchesFineIntegration) {
  const HydroDatabase db = RationalDatabase(2.0, 0.3, 1.0);
  RadiationFitOptions opt;
  opt.omega_max_rad_s = 10.0;
  const RadiationPair p = FitRadiation(db, opt).pairs[0];
  RadMatrix phi;
  RadVector gamma;
  DiscretisePair(p, 0.05, &phi, &gamma);
  // Step input u = 1: x(t) by many small RK4 steps vs the exact ZOH map.
  RadVector x_exact = RadVector::Zero(), x = RadVector::Zero();
  for (int i = 0; i < 40; ++i) x_exact = phi * x_exact + gamma;
  const int n = 40 * 500;
  const double h = 2.0 / n;
  for (int i = 0; i < n; ++i) {
    auto f = [&](const RadVector& y) -> RadVector { return p.a * y + p.b; };
    const RadVector k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                    k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((x - x_exact).norm(), 1e-9 * (1 + x.norm()));
}

TEST(Radiation, OsvFitQuality) {
  const HydroDatabase db = BuildStripTheoryDatabase(OsvParticulars{});
  const RadiationModel m = FitRadiation(db);
  EXPECT_GE(m.pairs.size(), 9u);  // 33, 35, 53, 55, 22, 24, 42, 44, 66 at least
  for (const auto& p : m.pairs) {
    std::printf("K%d%d order %d eps_K %.4f eps_t %.3f\n", p.i + 1, p.j + 1, p.order, p.error_freq,
                PairTimeError(db, p));
    EXPECT_LT(p.error_freq, 0.02) << p.i + 1 << p.j + 1;
    for (int r = 0; r < p.order; ++r) {
      // Stable: all eigenvalues in the left half plane.
      const Eigen::VectorXcd ev = p.a.topLeftCorner(p.order, p.order).eigenvalues();
      EXPECT_LT(ev(r).real(), 0.0);
    }
  }
}

}  // namespace
}  // namespace hils::sim::hydro
