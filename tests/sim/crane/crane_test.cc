// Crane/barge multibody and the composed crane-load system against independent references:
// closed-form kinematics, static balance, a hand-built linear 6-DOF model, and rate invariance.
#include "sim/crane/crane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/crane/crane_load_system.h"
#include "sim/crane/test_vessel.h"
#include "sim/multibody/mech_test_util.h"

namespace hils::sim::crane {
namespace {

using testing::LinearHydro;
using testing::MechTolerance;
using testing::StandInVessel;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSubmergedWeightN = (175e3 - 1025.0 * 22.3) * 9.81;

struct Rig {
  StandInVessel vessel;
  CraneParams crane;
  CraneModel model;
  CraneLoadParams params;
  LinearHydro hydro;
};

Rig MakeRig(double del_step_s) {
  Rig r;
  r.crane.del_step_s = del_step_s;
  manifold::ManifoldParams mp;
  const BargeParams barge = BalancedBarge(r.crane, r.vessel.Loading(manifold::SubmergedWeight(mp)));
  r.model = BuildCrane(r.crane, barge);
  r.params = MakeCraneLoadParams(r.model, rope::RopeParams{}, mp, winch::WinchParams{}, 1e-3);
  r.hydro.c = r.vessel.c_waterplane();
  r.hydro.damping = r.vessel.Damping();
  return r;
}

TEST(CraneTest, TipPositionMatchesClosedFormKinematics) {
  const CraneParams p;
  // Pedestal (-10, -6.5, 1.4) + 12 m up, boom foot 1.5 m outboard, 22 m at 75 deg, 16 m at -50 deg,
  // all in the vertical plane pointing to starboard (-y).
  const Vector3d expected(-10.0,
                          -6.5 - 1.5 - 22.0 * std::cos(75 * kDeg) - 16.0 * std::cos(50 * kDeg),
                          1.4 + 12.0 + 22.0 * std::sin(75 * kDeg) - 16.0 * std::sin(50 * kDeg));
  EXPECT_LT((TipInVesselFrame(p) - expected).norm(), 1e-12);
  const Rig r = MakeRig(0.005);
  const CraneState s = InitialCraneState(r.model);
  EXPECT_LT((TipPosition(r.model, s) - expected).norm(), 1e-12);
  EXPECT_LT(s.mb.residual, 1e-12);
  EXPECT_EQ(r.model.mb.num_rows, 4 * 6 + 6 + 6 + 6);  // rigid bodies, weld, 2 x (revolute + lock)
  // The tip is outboard of the starboard side (half beam 9 m), which makes roll move it.
  EXPECT_LT(expected.y(), -9.0 - 10.0);
}

TEST(CraneTest, BalancedBargeFloatsLevelWithTheHangingLoad) {
  const Rig r = MakeRig(0.005);
  const BargeParams& b = r.model.barge;
  const double g = 9.81, m_load = kSubmergedWeightN / g;
  const double m_crane = 60e3 + 70e3 + 40e3;
  EXPECT_NEAR(b.mass_kg + m_crane + m_load, r.vessel.displacement_kg(), 1e-6);
  EXPECT_NEAR(CraneRigidBodyMass(r.crane)(0, 0), m_crane, 1e-9);
  // Sum of weights' first moments (hull, crane parts, load at the tip) sits above B.
  Vector3d moment = b.mass_kg * b.p_OG + m_load * TipInVesselFrame(r.crane);
  const CraneState s = InitialCraneState(r.model);
  for (int body = 1; body < 4; ++body) {
    const auto& in = r.model.mb.inertias[body];
    moment += in.mass_kg * multibody::PointPosition(s.mb.q, body, in.p_BoBcm_B);
  }
  const Vector3d G = moment / r.vessel.displacement_kg();
  EXPECT_NEAR(G.x(), r.vessel.p_OB().x(), 1e-9);
  EXPECT_NEAR(G.y(), r.vessel.p_OB().y(), 1e-9);
}

TEST(CraneTest, StaticEquilibriumInCalmWater) {
  // Calm water, winch on its brake: rope tension equals the submerged weight (m - rho V) g,
  // the vessel stays at its equilibrium draft and heel (xi = 0), and nothing moves.
  const Rig r = MakeRig(0.005);
  CraneLoadState s = InitialCraneLoadState(r.params, 197.1);
  const BargeForceFn hydro = [&](const Vector6d& xi, const Vector6d& xd, double t) {
    return r.hydro(xi, xd, t);
  };
  double max_xi_m = 0.0, max_xi_rad = 0.0, max_dz = 0.0, max_dT = 0.0, max_res = 0.0;
  for (int k = 0; k < 60000; ++k) {
    s = Step(r.params, s, CraneLoadInputs{0.0, true}, hydro);
    max_xi_m = std::max(max_xi_m, s.xi.head<3>().cwiseAbs().maxCoeff());
    max_xi_rad = std::max(max_xi_rad, s.xi.tail<3>().cwiseAbs().maxCoeff());
    max_dz = std::max(max_dz, std::abs(ManifoldDepth(s) - 197.1));
    max_dT = std::max(max_dT, std::abs(s.rope.tension_N - kSubmergedWeightN));
    max_res = std::max(max_res, s.crane1.mb.residual);
  }
  EXPECT_LT(max_xi_m, 1e-6);
  EXPECT_LT(max_xi_rad, 1e-8);
  EXPECT_LT(max_dz, 1e-6);
  EXPECT_LT(max_dT, 1e-6 * kSubmergedWeightN);
  EXPECT_LT(max_res, MechTolerance::kConstraintResidual);
  EXPECT_EQ(s.warnings, 0);
  RecordProperty("max_xi_m", testing::Sci(max_xi_m));
  RecordProperty("max_residual", testing::Sci(max_res));
}

TEST(CraneTest, PayingOutLowersTheLoadAtTheWinchSpeed) {
  // Calm water, constant valve opening: after the start-up transient the manifold sinks at the
  // winch's steady rope speed (Eqs. 15-17 at rest with the tension = submerged weight + drag).
  const Rig r = MakeRig(0.005);
  CraneLoadState s = InitialCraneLoadState(r.params, 197.1);
  const BargeForceFn hydro = [&](const Vector6d& xi, const Vector6d& xd, double t) {
    return r.hydro(xi, xd, t);
  };
  const double cmd = 0.05;
  for (int k = 0; k < 60000; ++k) s = Step(r.params, s, CraneLoadInputs{cmd, false}, hydro);
  const double v = ManifoldDepthRate(s);
  const double drag = 0.5 * 1025.0 * 2.5 * 304.5 * v * v;
  const double v_winch = winch::SteadyRopeSpeed(r.params.winch, cmd, kSubmergedWeightN - drag);
  EXPECT_GT(v, 0.05);  // + valve = pay out = deeper
  // The stretched rope grows faster than the unstretched payout, d = L (1 + T/EA); the hull's
  // slow heel/heave response to the changed tension moves the tip a little.
  const double v_payout = WinchRopeSpeed(r.params, s);
  EXPECT_NEAR(v, v_payout * (1.0 + s.rope.tension_N / r.params.rope.ea_N) - s.v_WT.z(), 2e-3 * v);
  EXPECT_NEAR(v_payout, v_winch, 5e-3 * v_winch);
  RecordProperty("v_payout_mps", testing::Sci(v_payout));
  RecordProperty("v_winch_steady_mps", testing::Sci(v_winch));
  EXPECT_NEAR(s.rope.tension_N, kSubmergedWeightN - drag, 0.01 * kSubmergedWeightN);
  EXPECT_FALSE(s.rope.slack);
  EXPECT_EQ(s.warnings, 0);
}

// Linear 6-DOF model about O built by hand from the bodies (Fossen 2011 eq. 3.44 mass matrix,
// WAMIT manual eq. 3.1 gravity/buoyancy restoring); independent of the natural coordinates.
void LinearSixDof(const Rig& r, Matrix6d* M, Matrix6d* C) {
  M->setZero();
  C->setZero();
  const Eigen::VectorXd q0 = r.model.q0;
  auto skew = [](const Vector3d& a) {
    Matrix3d s;
    s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return s;
  };
  auto add_weight = [&](double W, const Vector3d& p) {  // downward W at p
    (*C)(3, 3) += -W * p.z();
    (*C)(4, 4) += -W * p.z();
    (*C)(3, 5) += W * p.x();
    (*C)(4, 5) += W * p.y();
  };
  for (int b = 0; b < 4; ++b) {
    const auto& in = r.model.mb.inertias[b];
    const Matrix3d R = multibody::BodyRotation(q0, b);
    const Vector3d c = multibody::PointPosition(q0, b, in.p_BoBcm_B);
    const Matrix3d S = skew(c);
    M->block<3, 3>(0, 0) += in.mass_kg * Matrix3d::Identity();
    M->block<3, 3>(0, 3) += -in.mass_kg * S;
    M->block<3, 3>(3, 0) += in.mass_kg * S;
    M->block<3, 3>(3, 3) += R * in.I_Bcm_B * R.transpose() - in.mass_kg * S * S;
    add_weight(in.mass_kg * 9.81, c);
  }
  *M += r.model.barge.a_inf;
  add_weight(-r.model.barge.buoyancy_N, r.model.barge.p_OB);
  add_weight(kSubmergedWeightN, TipInVesselFrame(r.crane));  // dead weight at the tip
  *C += r.hydro.c;
}

TEST(CraneTest, FreeOscillationPeriodsMatchLinearSixDofModel) {
  const Rig r = MakeRig(0.005);
  Matrix6d M, C;
  LinearSixDof(r, &M, &C);
  Eigen::EigenSolver<Matrix6d> es(M.inverse() * C);
  // Heave-, roll- and pitch-dominated modes: excite each along its mode shape, measure the period.
  for (int dof : {2, 3, 4}) {
    int best = -1;
    double best_share = 0.0;
    for (int i = 0; i < 6; ++i) {
      if (es.eigenvalues()[i].real() < 1e-6) continue;
      const Eigen::Matrix<double, 6, 1> v = es.eigenvectors().col(i).real();
      const double share = std::abs(v[dof]) / v.cwiseAbs().maxCoeff();
      if (share > best_share) best_share = share, best = i;
    }
    ASSERT_GE(best, 0);
    const double omega = std::sqrt(es.eigenvalues()[best].real());
    const double T_lin = 2.0 * std::numbers::pi / omega;
    Vector6d mode = es.eigenvectors().col(best).real();
    mode *= (dof == 2 ? 0.2 : 0.01) / mode[dof];  // 0.2 m heave or 0.01 rad
    CraneState s = DisplacedCraneState(r.model, mode);
    CraneInputs in;
    in.f_tip_W = Vector3d(0, 0, -kSubmergedWeightN);
    std::vector<double> x;
    const double h = r.crane.del_step_s;
    double max_res = 0.0;
    for (int k = 0; k < static_cast<int>(8 * T_lin / h); ++k) {
      in.f_hydro = -r.hydro.c * Xi(r.model, s);
      s = Step(r.model, s, in);
      x.push_back(Xi(r.model, s)[dof]);
      max_res = std::max(max_res, s.mb.residual);
    }
    int n = 0;
    const double T = testing::MeanPeriodFromUpCrossings(x, h, 0.0, &n);
    ASSERT_GE(n, 6);
    EXPECT_NEAR(T, T_lin, 5e-4 * T_lin) << "dof " << dof;
    EXPECT_LT(max_res, MechTolerance::kConstraintResidual);
    RecordProperty("period_dof" + std::to_string(dof) + "_s", testing::Sci(T));
  }
}

TEST(CraneTest, LockedCraneMovesRigidlyWithTheHull) {
  Rig r = MakeRig(0.005);
  r.hydro.wave_amplitude << 0, 2e5, 5e6, 4e6, 1e7, 0;
  CraneLoadState s = InitialCraneLoadState(r.params, 197.1);
  const BargeForceFn hydro = [&](const Vector6d& xi, const Vector6d& xd, double t) {
    return r.hydro(xi, xd, t);
  };
  double worst = 0.0, max_roll = 0.0;
  for (int k = 0; k < 30000; ++k) {
    s = Step(r.params, s, CraneLoadInputs{0.0, true}, hydro);
    if (s.substep != 0) continue;
    const Eigen::VectorXd& q = s.crane1.mb.q;
    const Vector3d rigid = q.segment<3>(0) + multibody::BodyRotation(q, 0) * r.model.p_OT;
    worst = std::max(worst, (TipPosition(r.model, s.crane1) - rigid).norm());
    max_roll = std::max(max_roll, std::abs(s.xi[3]));
  }
  EXPECT_GT(max_roll, 0.005);  // the excitation really rolls the vessel
  EXPECT_LT(worst, 1e-8);
}

TEST(CraneTest, RegularWaveResponseMatchesFrequencyDomainWithHangingLoad) {
  // Harmonic heave/roll excitation of hull + crane + rope + manifold (drag off, so linear) in the
  // time domain against the frequency-domain solve, written here independently:
  //   [-w^2 (M + A + M_L) + i w B + C] xi = X,  M_L = sum_i m_dyn,i j_i j_i^T,
  //   m_dyn,i = k_i m_i / (k_i - w^2 m_i),  k_z = EA/L (1 + i w beta),  k_x = k_y = T/L,
  // j_i the tip's displacement along world axis i per unit xi (small rotations).
  Rig r = MakeRig(0.005);
  manifold::ManifoldParams& mp = r.params.manifold;
  mp.drag_coeff_x = mp.drag_coeff_y = mp.drag_coeff_z = 0.0;
  const double w = 2.0 * std::numbers::pi / 10.0;
  r.hydro.wave_omega = w;
  r.hydro.wave_amplitude << 0, 0, 4e6, 3e6, 0, 0;  // sin(w t): complex amplitude -i X
  CraneLoadState s = InitialCraneLoadState(r.params, 197.1);
  const BargeForceFn hydro = [&](const Vector6d& xi, const Vector6d& xd, double t) {
    return r.hydro(xi, xd, t);
  };
  // Amplitudes at w by Fourier projection over 20 wave periods (rejects the undamped 36 s
  // pendulum swing of the drag-free load that a peak measure would pick up).
  const double t_end = 300.0, window = 200.0;
  std::complex<double> f_heave = 0.0, f_roll = 0.0, f_tip = 0.0, f_load = 0.0;
  int n = 0;
  for (int k = 0; k < static_cast<int>(t_end / 1e-3); ++k) {
    s = Step(r.params, s, CraneLoadInputs{0.0, true}, hydro);
    const double t = Time(r.params, s);
    if (t <= t_end - window) continue;
    const std::complex<double> e = std::exp(std::complex<double>(0.0, -w * t));
    f_heave += s.xi[2] * e;
    f_roll += s.xi[3] * e;
    f_tip += TipHeave(r.params, s) * e;
    f_load += (ManifoldDepth(s) - 197.1) * e;
    ++n;
  }
  Vector6d peak = Vector6d::Zero();
  peak[2] = 2.0 * std::abs(f_heave) / n;
  peak[3] = 2.0 * std::abs(f_roll) / n;
  const double peak_tip = 2.0 * std::abs(f_tip) / n, peak_load = 2.0 * std::abs(f_load) / n;
  using cd = std::complex<double>;
  Matrix6d M, C;
  LinearSixDof(r, &M, &C);
  const Vector3d p = TipInVesselFrame(r.crane);
  Eigen::Matrix<double, 3, 6> j = Eigen::Matrix<double, 3, 6>::Zero();
  j.block<3, 3>(0, 0).setIdentity();
  j.block<3, 3>(0, 3) << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // -S(p)
  const double L = s.winch.payout_m, ea = r.params.rope.ea_N;
  const cd kz = ea / L * cd(1.0, w * r.params.rope.damping_beta_s);
  const cd kxy = kSubmergedWeightN / (L + kSubmergedWeightN * L / ea);
  const cd k[3] = {kxy, kxy, kz};
  const double m_i[3] = {175e3 + mp.added_mass_x_kg, 175e3 + mp.added_mass_y_kg,
                         175e3 + mp.added_mass_z_kg};
  Eigen::Matrix<cd, 6, 6> Z = (-w * w * M + C).cast<cd>();
  Z.diagonal() += cd(0.0, w) * r.hydro.damping.cast<cd>();
  for (int i = 0; i < 3; ++i) {
    const cd md = k[i] * m_i[i] / (k[i] - w * w * m_i[i]);
    Z -= w * w * md * (j.row(i).transpose() * j.row(i)).cast<cd>();
  }
  const Eigen::Matrix<cd, 6, 1> X = -cd(0.0, 1.0) * r.hydro.wave_amplitude.cast<cd>();
  const Eigen::Matrix<cd, 6, 1> xi = Z.fullPivLu().solve(X);
  const cd tip = (j.row(2).cast<cd>() * xi)(0);
  const cd load = kz / (kz - w * w * m_i[2]) * tip;
  EXPECT_NEAR(peak[2], std::abs(xi[2]), 0.01 * std::abs(xi[2]));
  EXPECT_NEAR(peak[3], std::abs(xi[3]), 0.02 * std::abs(xi[3]));
  EXPECT_NEAR(peak_tip, std::abs(tip), 0.02 * std::abs(tip));
  EXPECT_NEAR(peak_load, std::abs(load), 0.02 * std::abs(load));
  RecordProperty("roll_td_over_fd", testing::Sci(peak[3] / std::abs(xi[3])));
  RecordProperty("heave_td_over_fd", testing::Sci(peak[2] / std::abs(xi[2])));
  RecordProperty("tip_td_over_fd", testing::Sci(peak_tip / std::abs(tip)));
  RecordProperty("load_td_over_fd", testing::Sci(peak_load / std::abs(load)));
}

struct Series {
  std::vector<double> depth, tip;
};

Series RunWaves(double del_step_s, double seconds) {
  Rig r = MakeRig(del_step_s);
  r.hydro.wave_amplitude << 0, 2e5, 5e6, 4e6, 1e7, 0;
  CraneLoadState s = InitialCraneLoadState(r.params, 197.1);
  const BargeForceFn hydro = [&](const Vector6d& xi, const Vector6d& xd, double t) {
    return r.hydro(xi, xd, t);
  };
  Series out;
  for (int k = 0; k < static_cast<int>(seconds / 1e-3); ++k) {
    s = Step(r.params, s, CraneLoadInputs{0.0, true}, hydro);
    out.depth.push_back(ManifoldDepth(s));
    out.tip.push_back(TipHeave(r.params, s));
  }
  return out;
}

TEST(CraneTest, MultiRateDelStepDoesNotChangeResults) {
  const double seconds = 40.0;
  const Series ref = RunWaves(0.001, seconds);  // single rate: DEL at the plant step
  auto amplitude = [](const std::vector<double>& x) {
    return 0.5 * (*std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()));
  };
  const double a_depth = amplitude(ref.depth), a_tip = amplitude(ref.tip);
  ASSERT_GT(a_tip, 0.1);
  for (double h : {0.005, 0.010}) {
    const Series s = RunWaves(h, seconds);
    double d_depth = 0.0, d_tip = 0.0;
    for (size_t i = 0; i < ref.depth.size(); ++i) {
      d_depth = std::max(d_depth, std::abs(s.depth[i] - ref.depth[i]));
      d_tip = std::max(d_tip, std::abs(s.tip[i] - ref.tip[i]));
    }
    EXPECT_LT(d_depth, 0.005 * a_depth) << "del step " << h;
    EXPECT_LT(d_tip, 0.005 * a_tip) << "del step " << h;
    RecordProperty("depth_diff_rel_" + std::to_string(static_cast<int>(h * 1e3)) + "ms",
                   testing::Sci(d_depth / a_depth));
    RecordProperty("tip_diff_rel_" + std::to_string(static_cast<int>(h * 1e3)) + "ms",
                   testing::Sci(d_tip / a_tip));
  }
}

TEST(CraneTest, LoaderReadsDegreesTonnesAndNestedArms) {
  const auto n = config::Node::LoadString(
      "pedestal_base_m: [-12, -6, 1.5]\nslew_deg: -80\npedestal_mass_t: 55\n"
      "lower_arm: {length_m: 24, elevation_deg: 70}\ndel_step_s: 0.01\n",
      "crane.yaml");
  const CraneParams p = LoadCraneParams(n);
  EXPECT_DOUBLE_EQ(p.p_OP.x(), -12.0);
  EXPECT_NEAR(p.slew_rad, -80 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(p.pedestal_mass_kg, 55e3);
  EXPECT_DOUBLE_EQ(p.lower.length_m, 24.0);
  EXPECT_NEAR(p.lower.elevation_rad, 70 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(p.upper.length_m, 16.0);  // default kept
  const auto bad = config::Node::LoadString("slew_deg: -90\nupper_arm: {lenght_m: 3}\n", "c.yaml");
  try {
    LoadCraneParams(bad);
    FAIL() << "unknown key accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hils::sim::crane
