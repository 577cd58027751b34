#include "sim/hydro/radiation.h"

#include <cmath>
#include <complex>
#include <numbers>

#include <unsupported/Eigen/MatrixFunctions>

namespace hils::sim::hydro {
namespace {

using cd = std::complex<double>;

struct KernelData {
  std::vector<double> w;
  std::vector<cd> k;
};

KernelData Data(const HydroDatabase& db, int i, int j) {
  KernelData d;
  for (size_t n = 0; n < db.omega_rad_s.size(); ++n) {
    const double w = db.omega_rad_s[n];
    d.w.push_back(w);
    d.k.push_back(cd(db.damping[n](i, j), w * (db.added_mass[n](i, j) - db.a_inf(i, j))));
  }
  return d;
}

// Polynomial with real coefficients c[0] + c[1] s + ... evaluated at complex s.
cd Poly(const Eigen::VectorXd& c, cd s) {
  cd r = 0.0;
  for (int m = static_cast<int>(c.size()) - 1; m >= 0; --m) r = r * s + c(m);
  return r;
}

struct Fit {
  Eigen::VectorXd p;  // numerator coefficients, p(0) = 0, size n
  Eigen::VectorXd q;  // denominator, monic, size n + 1
  double error = 1e300;
};

// Numerator LS with the denominator fixed: min sum |P(s)/Q(s) - K|^2.
Eigen::VectorXd FitNumerator(const std::vector<cd>& s, const std::vector<cd>& k,
                             const Eigen::VectorXd& q, int n) {
  const int rows = static_cast<int>(s.size());
  Eigen::MatrixXd a(2 * rows, n - 1);
  Eigen::VectorXd b(2 * rows);
  for (int r = 0; r < rows; ++r) {
    const cd qs = Poly(q, s[r]);
    for (int m = 1; m < n; ++m) {
      const cd e = std::pow(s[r], m) / qs;
      a(2 * r, m - 1) = e.real();
      a(2 * r + 1, m - 1) = e.imag();
    }
    b(2 * r) = k[r].real();
    b(2 * r + 1) = k[r].imag();
  }
  Eigen::VectorXd pm = a.colPivHouseholderQr().solve(b);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  p.tail(n - 1) = pm;
  return p;
}

double FitError(const std::vector<cd>& s, const std::vector<cd>& k, const Fit& f) {
  double num = 0, den = 0;
  for (size_t r = 0; r < s.size(); ++r) {
    num += std::norm(Poly(f.p, s[r]) / Poly(f.q, s[r]) - k[r]);
    den += std::norm(k[r]);
  }
  return std::sqrt(num / den);
}

Fit FitOrder(const std::vector<cd>& s, const std::vector<cd>& k, int n) {
  const int rows = static_cast<int>(s.size());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n + 1);
  q(n) = 1.0;
  std::vector<double> weight(rows, 1.0);
  Fit best;
  for (int it = 0; it < 30; ++it) {
    // Unknowns: p_1..p_{n-1}, q_0..q_{n-1}. P(s) - K Q'(s) = K s^n.
    Eigen::MatrixXd a(2 * rows, 2 * n - 1);
    Eigen::VectorXd b(2 * rows);
    for (int r = 0; r < rows; ++r) {
      const double wt = weight[r];
      for (int m = 1; m < n; ++m) {
        const cd e = std::pow(s[r], m) * wt;
        a(2 * r, m - 1) = e.real();
        a(2 * r + 1, m - 1) = e.imag();
      }
      for (int m = 0; m < n; ++m) {
        const cd e = -k[r] * std::pow(s[r], m) * wt;
        a(2 * r, n - 1 + m) = e.real();
        a(2 * r + 1, n - 1 + m) = e.imag();
      }
      const cd rhs = k[r] * std::pow(s[r], n) * wt;
      b(2 * r) = rhs.real();
      b(2 * r + 1) = rhs.imag();
    }
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
    q.head(n) = x.tail(n);
    for (int r = 0; r < rows; ++r) weight[r] = 1.0 / std::max(1e-12, std::abs(Poly(q, s[r])));
  }
  // Stabilise: reflect right-half-plane poles (Perez & Fossen 2009, sec. 4).
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int m = 0; m < n; ++m) comp(0, m) = -q(n - 1 - m);
  for (int m = 1; m < n; ++m) comp(m, m - 1) = 1.0;
  Eigen::VectorXcd poles = comp.eigenvalues();
  Eigen::VectorXcd poly = Eigen::VectorXcd::Zero(n + 1);
  poly(0) = 1.0;  // highest first
  for (int m = 0; m < n; ++m) {
    cd pole = poles(m);
    if (pole.real() >= 0) pole = cd(-std::max(std::abs(pole.real()), 1e-3), pole.imag());
    Eigen::VectorXcd next = Eigen::VectorXcd::Zero(n + 1);
    for (int c = 0; c <= m; ++c) {
      next(c) += poly(c);
      next(c + 1) -= pole * poly(c);
    }
    poly = next;
  }
  for (int m = 0; m <= n; ++m) q(m) = poly(n - m).real();
  best.q = q;
  best.p = FitNumerator(s, k, q, n);
  best.error = FitError(s, k, best);
  return best;
}

// max |K_ij(jw)| over the table and the frequency where it is reached (1 rad/s when K = 0).
std::pair<double, double> KernelPeak(const KernelData& d) {
  double kmax = 0.0, w_at = 1.0;
  for (size_t r = 0; r < d.k.size(); ++r) {
    if (std::abs(d.k[r]) > kmax) {
      kmax = std::abs(d.k[r]);
      w_at = d.w[r];
    }
  }
  return {kmax, w_at};
}

}  // namespace

double RetardationKernel(const HydroDatabase& db, int i, int j, double t_s) {
  double sum = 0.0, w_prev = 0.0, f_prev = 0.0;
  for (size_t n = 0; n < db.omega_rad_s.size(); ++n) {
    const double w = db.omega_rad_s[n];
    // Sub-sample each interval so cos(w t) is resolved at long t.
    const int sub = std::max(1, static_cast<int>(std::ceil((w - w_prev) * t_s / 0.3)));
    const double b0 = n == 0 ? 0.0 : db.damping[n - 1](i, j);
    const double b1 = db.damping[n](i, j);
    for (int m = 1; m <= sub; ++m) {
      const double u = static_cast<double>(m) / sub;
      const double ww = w_prev + u * (w - w_prev);
      const double f = (b0 + u * (b1 - b0)) * std::cos(ww * t_s);
      sum += 0.5 * (f + f_prev) * (w - w_prev) / sub;
      f_prev = f;
    }
    w_prev = w;
  }
  return 2.0 / std::numbers::pi * sum;
}

std::complex<double> PairResponse(const RadiationPair& p, double omega_rad_s) {
  const int n = p.order;
  Eigen::MatrixXcd m =
      cd(0, omega_rad_s) * Eigen::MatrixXcd::Identity(n, n) - p.a.topLeftCorner(n, n).cast<cd>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(p.b.head(n).cast<cd>());
  return (p.c.head(n).cast<cd>() * x)(0);
}

double PairImpulse(const RadiationPair& p, double t_s) {
  const int n = p.order;
  const Eigen::MatrixXd e = (p.a.topLeftCorner(n, n) * t_s).exp();
  return (p.c.head(n) * e * p.b.head(n))(0);
}

void DiscretisePair(const RadiationPair& p, double dt_s, RadMatrix* phi, RadVector* gamma) {
  const int n = p.order;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 1, n + 1);
  aug.topLeftCorner(n, n) = p.a.topLeftCorner(n, n) * dt_s;
  aug.topRightCorner(n, 1) = p.b.head(n) * dt_s;
  const Eigen::MatrixXd e = aug.exp();
  phi->setZero();
  gamma->setZero();
  phi->topLeftCorner(n, n) = e.topLeftCorner(n, n);
  gamma->head(n) = e.topRightCorner(n, 1);
}

RadiationModel FitRadiation(const HydroDatabase& db, const RadiationFitOptions& opt) {
  RadiationModel model;
  double peak[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 6; ++i)
    for (const cd& k : Data(db, i, i).k) peak[i] = std::max(peak[i], std::abs(k));
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const KernelData d = Data(db, i, j);
      const auto [kmax, w_at] = KernelPeak(d);
      if (kmax <= 0.0 || kmax < opt.significance * std::sqrt(peak[i] * peak[j])) continue;
      // Normalise: s' = j w / w_at, K' = K / kmax.
      std::vector<cd> s, k;
      for (size_t r = 0; r < d.w.size(); ++r) {
        if (d.w[r] > opt.omega_max_rad_s) continue;
        s.push_back(cd(0.0, d.w[r] / w_at));
        k.push_back(d.k[r] / kmax);
      }
      Fit best;
      int best_n = 0;
      for (int n = opt.min_order; n <= opt.max_order; ++n) {
        Fit f = FitOrder(s, k, n);
        if (f.error < best.error - 1e-4) {
          best = f;
          best_n = n;
        }
        if (best.error < opt.target_error) break;
      }
      RadiationPair pair;
      pair.i = i;
      pair.j = j;
      pair.order = best_n;
      const int n = best_n;
      // Controllable canonical form in normalised time, then t = t' / w_at.
      for (int m = 0; m < n; ++m) pair.a(n - 1, m) = -best.q(m) * w_at;
      for (int m = 0; m + 1 < n; ++m) pair.a(m, m + 1) = w_at;
      pair.b(n - 1) = w_at;
      for (int m = 0; m < n; ++m) pair.c(m) = best.p(m) * kmax;
      pair.error_freq = best.error;
      model.pairs.push_back(pair);
    }
  }
  return model;
}

double PairTimeError(const HydroDatabase& db, const RadiationPair& pair) {
  const double w_at = KernelPeak(Data(db, pair.i, pair.j)).second;
  const double t_max = 20.0 * 2.0 * std::numbers::pi / w_at;
  double num = 0.0, den = 0.0;
  for (int r = 0; r <= 400; ++r) {
    const double t = t_max * r / 400.0;
    const double kt = RetardationKernel(db, pair.i, pair.j, t);
    num += std::pow(PairImpulse(pair, t) - kt, 2);
    den += kt * kt;
  }
  return std::sqrt(num / std::max(den, 1e-300));
}

}  // namespace hils::sim::hydro
