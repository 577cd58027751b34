// Radiation memory of the Cummins (1962) equation and its state-space approximation.
//
//   (M + A_inf) xi_dd + int_0^t K(t - s) xi_d(s) ds + ... = F
//   K_ij(t) = (2/pi) int_0^inf B_ij(w) cos(w t) dw                    (Ogilvie 1964)
//   K_ij(jw) = B_ij(w) + j w (A_ij(w) - A_inf,ij)
// Each significant ordered pair (i, j) gets a SISO model K_ij(s) = P(s)/Q(s) with P(0) = 0,
// deg P = n - 1, deg Q = n, fitted in the frequency domain (Perez & Fossen 2009, "A Matlab
// toolbox for parametric identification of radiation-force models of ships and offshore
// structures", Modeling, Identification and Control 30(1)): Sanathanan-Koerner iterated linear
// least squares on normalised frequency, unstable poles reflected into the left half plane,
// numerator refitted. State layout per pair: x (n, controllable canonical form), input xi_d_j
// (m/s or rad/s), output mu_ij (N or N m); mu_i = sum_j C_ij x_ij.
// Fit quality: eps_K = ||K_fit(jw) - K(jw)||_2 / ||K(jw)||_2 on the data grid and
// eps_t = ||k_fit(t) - K(t)||_2 / ||K(t)||_2 on t in [0, t_max].
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "sim/hydro/hydro_database.h"

namespace hils::sim::hydro {

inline constexpr int kMaxRadiationOrder = 6;
using RadMatrix = Eigen::Matrix<double, kMaxRadiationOrder, kMaxRadiationOrder>;
using RadVector = Eigen::Matrix<double, kMaxRadiationOrder, 1>;
using RadRow = Eigen::Matrix<double, 1, kMaxRadiationOrder>;

/// One fitted kernel K_ij(s) = c (sI - A)^-1 b, continuous time, zero-padded to kMaxRadiationOrder.
struct RadiationPair {
  int i = 0, j = 0;  ///< output mode i, input mode j (0-based)
  int order = 0;
  RadMatrix a = RadMatrix::Zero();
  RadVector b = RadVector::Zero();
  RadRow c = RadRow::Zero();
  double error_freq = 0.0;  ///< eps_K
};

struct RadiationFitOptions {
  int min_order = 2;
  int max_order = kMaxRadiationOrder;
  double target_error = 0.01;    ///< lowest order with eps_K below this is taken
  double omega_max_rad_s = 3.0;  ///< data above this (short waves, irregular frequencies) unused
  double significance = 0.02;  ///< pairs with max|K_ij| < this * sqrt(max|K_ii| max|K_jj|) skipped
};

struct RadiationModel {
  std::vector<RadiationPair> pairs;
};

/// K_ij(t) by trapezoidal quadrature of the tabulated B_ij(w) (from w = 0, B(0) = 0).
double RetardationKernel(const HydroDatabase& db, int i, int j, double t_s);

/// Fits every significant pair of the database.
RadiationModel FitRadiation(const HydroDatabase& db, const RadiationFitOptions& options = {});

/// eps_t = ||h(t) - K(t)|| / ||K(t)|| of a fitted pair: its impulse response h against the
/// cosine transform K of the database's B_ij, on 401 points over 20 periods of the kernel's
/// peak frequency. A diagnostic (the plant does not need it, so FitRadiation leaves it out).
double PairTimeError(const HydroDatabase& db, const RadiationPair& pair);

/// K_ij(jw) of a fitted pair.
std::complex<double> PairResponse(const RadiationPair& p, double omega_rad_s);

/// Impulse response c e^{A t} b of a fitted pair.
double PairImpulse(const RadiationPair& p, double t_s);

/// Exact zero-order-hold discretisation of a pair: x+ = phi x + gamma u.
void DiscretisePair(const RadiationPair& p, double dt_s, RadMatrix* phi, RadVector* gamma);

}  // namespace hils::sim::hydro
