#include "sim/crane/crane.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace hils::sim::crane {

namespace {

using multibody::BodyInertia;

Matrix3d Skew(const Vector3d& a) {
  Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Parallel-axis term m ((d.d) I - d d^T).
Matrix3d Steiner(double m, const Vector3d& d) {
  return m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
}

Vector3d SlewDir(const CraneParams& p) {
  return Vector3d(std::cos(p.slew_rad), std::sin(p.slew_rad), 0.0);
}
Vector3d JointAxis(const CraneParams& p) { return SlewDir(p).cross(Vector3d::UnitZ()); }
Vector3d ArmDir(const CraneParams& p, const ArmParams& a) {
  return std::cos(a.elevation_rad) * SlewDir(p) + std::sin(a.elevation_rad) * Vector3d::UnitZ();
}

struct Part {
  BodyInertia inertia;
  Vector3d p_WBo;
  Matrix3d R_WB;
};

Part PedestalPart(const CraneParams& p) {
  Part part;
  const Vector3d s = SlewDir(p);
  part.R_WB.col(0) = s;
  part.R_WB.col(1) = Vector3d::UnitZ().cross(s);
  part.R_WB.col(2) = Vector3d::UnitZ();
  part.p_WBo = p.p_OP;
  const double m = p.pedestal_mass_kg, r = p.pedestal_radius_m, h = p.pedestal_height_m;
  part.inertia.mass_kg = m;
  part.inertia.p_BoBcm_B = Vector3d(0, 0, 0.5 * h);
  // Thin-walled cylinder.
  const double a = m * (0.5 * r * r + h * h / 12.0);
  part.inertia.I_Bcm_B = Vector3d(a, a, m * r * r).asDiagonal();
  return part;
}

Part ArmPart(const CraneParams& p, const ArmParams& arm, const Vector3d& root) {
  Part part;
  part.R_WB.col(0) = ArmDir(p, arm);
  part.R_WB.col(1) = JointAxis(p);
  part.R_WB.col(2) = part.R_WB.col(0).cross(part.R_WB.col(1));
  part.p_WBo = root;
  const double m = arm.mass_kg, L = arm.length_m, b = arm.section_width_m, h = arm.section_height_m;
  part.inertia.mass_kg = m;
  part.inertia.p_BoBcm_B = Vector3d(arm.cog_fraction * L, 0, 0);
  part.inertia.I_Bcm_B =
      (Vector3d(b * b + h * h, L * L + h * h, L * L + b * b) * (m / 12.0)).asDiagonal();
  return part;
}

Vector3d BoomFoot(const CraneParams& p) {
  return p.p_OP + p.pedestal_height_m * Vector3d::UnitZ() + p.boom_foot_offset_m * SlewDir(p);
}
Vector3d Knuckle(const CraneParams& p) {
  return BoomFoot(p) + p.lower.length_m * ArmDir(p, p.lower);
}

std::vector<Part> CraneParts(const CraneParams& p) {
  return {PedestalPart(p), ArmPart(p, p.lower, BoomFoot(p)), ArmPart(p, p.upper, Knuckle(p))};
}

}  // namespace

Vector3d TipInVesselFrame(const CraneParams& p) {
  return Knuckle(p) + p.upper.length_m * ArmDir(p, p.upper);
}

double CraneMass(const CraneParams& p) {
  return p.pedestal_mass_kg + p.lower.mass_kg + p.upper.mass_kg;
}

Matrix6d CraneRigidBodyMass(const CraneParams& p) {
  Matrix6d M = Matrix6d::Zero();
  for (const Part& part : CraneParts(p)) {
    const double m = part.inertia.mass_kg;
    const Vector3d r = part.p_WBo + part.R_WB * part.inertia.p_BoBcm_B;
    const Matrix3d I_G = part.R_WB * part.inertia.I_Bcm_B * part.R_WB.transpose();
    const Matrix3d S = Skew(r);
    M.block<3, 3>(0, 0) += m * Matrix3d::Identity();
    M.block<3, 3>(0, 3) += -m * S;
    M.block<3, 3>(3, 0) += m * S;
    M.block<3, 3>(3, 3) += I_G - m * S * S;
  }
  return M;
}

BargeParams BalancedBarge(const CraneParams& crane, const ShipLoading& ship) {
  const double g = ship.gravity_mps2;
  const double m_load = ship.static_tip_load_N / g;
  const double m_ship = ship.displacement_kg - m_load;
  const double m_crane = CraneMass(crane);
  BargeParams b;
  b.mass_kg = m_ship - m_crane;
  if (b.mass_kg <= 0.0)
    throw std::invalid_argument(fmt::format(
        "BalancedBarge: displacement {:.0f} kg does not carry crane {:.0f} kg + load {:.0f} kg",
        ship.displacement_kg, m_crane, m_load));
  const Vector3d tip = TipInVesselFrame(crane);
  Vector3d G_ship = (ship.displacement_kg * ship.p_OB - m_load * tip) / m_ship;
  G_ship.z() = ship.z_G_m;
  Vector3d first_moment = Vector3d::Zero();
  Matrix3d I_parts = Matrix3d::Zero();  // crane parts about G_ship
  for (const Part& part : CraneParts(crane)) {
    const double m = part.inertia.mass_kg;
    const Vector3d c = part.p_WBo + part.R_WB * part.inertia.p_BoBcm_B;
    first_moment += m * c;
    I_parts += part.R_WB * part.inertia.I_Bcm_B * part.R_WB.transpose() + Steiner(m, c - G_ship);
  }
  b.p_OG = (m_ship * G_ship - first_moment) / b.mass_kg;
  const Vector3d k = ship.radii_of_gyration_m;
  const Matrix3d I_ship =
      m_ship * Vector3d(k.x() * k.x(), k.y() * k.y(), k.z() * k.z()).asDiagonal();
  b.I_G = I_ship - I_parts - Steiner(b.mass_kg, b.p_OG - G_ship);
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(b.I_G);
  const Vector3d ev = es.eigenvalues();
  if (ev.minCoeff() <= 0.0 || ev(2) >= ev(0) + ev(1))
    throw std::invalid_argument(
        "BalancedBarge: radii of gyration too small for the crane's inertia (hull inertia not "
        "physical)");
  b.a_inf = ship.a_inf;
  b.buoyancy_N = ship.displacement_kg * g;
  b.p_OB = ship.p_OB;
  return b;
}

CraneModel BuildCrane(const CraneParams& crane, const BargeParams& barge) {
  CraneModel m;
  m.crane = crane;
  m.barge = barge;
  multibody::MultibodyBuilder b;
  BodyInertia hull;
  hull.mass_kg = barge.mass_kg;
  hull.p_BoBcm_B = barge.p_OG;
  hull.I_Bcm_B = barge.I_G;
  m.barge_body = b.AddBody("barge", hull, Vector3d::Zero(), Matrix3d::Identity());
  const std::vector<Part> parts = CraneParts(crane);
  m.pedestal_body = b.AddBody("pedestal", parts[0].inertia, parts[0].p_WBo, parts[0].R_WB);
  m.lower_body = b.AddBody("lower_arm", parts[1].inertia, parts[1].p_WBo, parts[1].R_WB);
  m.upper_body = b.AddBody("upper_arm", parts[2].inertia, parts[2].p_WBo, parts[2].R_WB);
  const Vector3d axis = JointAxis(crane);
  b.AddWeld(m.pedestal_body, m.barge_body, crane.p_OP, "deck");
  b.AddRevolute(m.lower_body, m.pedestal_body, BoomFoot(crane), axis, "boom_foot");
  b.AddAngleLock(m.lower_body, m.pedestal_body, axis, "boom_foot");
  b.AddRevolute(m.upper_body, m.lower_body, Knuckle(crane), axis, "knuckle");
  b.AddAngleLock(m.upper_body, m.lower_body, axis, "knuckle");
  // Barge coupling: xi = H (q - q0), M += H^T A_inf H.
  m.H.setZero();
  for (int i = 0; i < 3; ++i) m.H(i, i) = 1.0;
  m.H(3, 8) = 0.5;    // v_z
  m.H(3, 10) = -0.5;  // w_y
  m.H(4, 9) = 0.5;    // w_x
  m.H(4, 5) = -0.5;   // u_z
  m.H(5, 4) = 0.5;    // u_y
  m.H(5, 6) = -0.5;   // v_x
  b.AddMassBlock(m.barge_body, m.H.transpose() * barge.a_inf * m.H);
  m.mb = b.Build(crane.constraint_tolerance);
  m.q0 = b.q0();
  m.p_tip_upper = Vector3d(crane.upper.length_m, 0, 0);
  m.p_OT = TipInVesselFrame(crane);
  return m;
}

CraneState InitialCraneState(const CraneModel& m) {
  CraneState s;
  s.mb = multibody::InitialState(m.mb, m.q0);
  return s;
}

CraneState DisplacedCraneState(const CraneModel& m, const Vector6d& xi) {
  CraneState s = InitialCraneState(m);
  const Vector3d theta = xi.segment<3>(3);
  const Matrix3d R = theta.norm() > 0.0
                         ? Matrix3d(Eigen::AngleAxisd(theta.norm(), theta.normalized()))
                         : Matrix3d::Identity();
  for (int b = 0; b < m.mb.num_bodies; ++b) {
    s.mb.q.segment<3>(12 * b) = R * m.q0.segment<3>(12 * b) + xi.segment<3>(0);
    for (int k = 1; k < 4; ++k)
      s.mb.q.segment<3>(12 * b + 3 * k) = R * m.q0.segment<3>(12 * b + 3 * k);
  }
  s.mb.residual = multibody::ConstraintResidual(m.mb, s.mb.q).cwiseAbs().maxCoeff();
  return s;
}

void GeneralisedForce(const CraneModel& m, const CraneState& s, const CraneInputs& in,
                      Eigen::VectorXd* Q) {
  Q->setZero(m.mb.n());
  multibody::AddGravity(m.mb, s.mb.q, Vector3d(0, 0, -m.crane.gravity_mps2), Q);
  multibody::AddPointForce(Q, m.barge_body, m.barge.p_OB, Vector3d(0, 0, m.barge.buoyancy_N));
  Q->segment<12>(12 * m.barge_body) += m.H.transpose() * in.f_hydro;
  multibody::AddPointForce(Q, m.upper_body, m.p_tip_upper, in.f_tip_W);
}

Eigen::VectorXd GeneralisedForce(const CraneModel& m, const CraneState& s, const CraneInputs& in) {
  Eigen::VectorXd Q;
  GeneralisedForce(m, s, in, &Q);
  return Q;
}

void StepInPlace(const CraneModel& m, CraneState* s, const CraneInputs& in, CraneStepWork* w) {
  GeneralisedForce(m, *s, in, &w->Q);
  multibody::StepInPlace(m.mb, &s->mb, w->Q, m.crane.del_step_s, &w->mb);
}

CraneState Step(const CraneModel& m, const CraneState& s, const CraneInputs& in) {
  CraneState out = s;
  CraneStepWork work;
  StepInPlace(m, &out, in, &work);
  return out;
}

Vector6d Xi(const CraneModel& m, const CraneState& s) {
  return m.H * (s.mb.q.segment<12>(12 * m.barge_body) - m.q0.segment<12>(12 * m.barge_body));
}

Vector6d XiDot(const CraneModel& m, const CraneState& s) {
  const double h = m.crane.del_step_s;
  return m.H * (s.mb.v_half.segment<12>(12 * m.barge_body) +
                0.5 * h * s.mb.a_prev.segment<12>(12 * m.barge_body));
}

Vector3d TipPosition(const CraneModel& m, const CraneState& s) {
  return multibody::PointPosition(s.mb.q, m.upper_body, m.p_tip_upper);
}

Vector3d TipVelocity(const CraneModel& m, const CraneState& s) {
  const double h = m.crane.del_step_s;
  const Eigen::Matrix<double, 12, 1> v = s.mb.v_half.segment<12>(12 * m.upper_body) +
                                         0.5 * h * s.mb.a_prev.segment<12>(12 * m.upper_body);
  const Vector3d& a = m.p_tip_upper;
  return v.segment<3>(0) + a.x() * v.segment<3>(3) + a.y() * v.segment<3>(6) +
         a.z() * v.segment<3>(9);
}

namespace {
ArmParams LoadArm(const config::Node& n, ArmParams a) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  a.length_m = n.Number("length_m", 1.0, 200.0, a.length_m);
  a.mass_kg = n.Number("mass_t", 0.1, 5000.0, a.mass_kg / 1e3) * 1e3;
  a.elevation_rad = n.Number("elevation_deg", -90.0, 90.0, a.elevation_rad / kDeg) * kDeg;
  a.cog_fraction = n.Number("cog_fraction", 0.0, 1.0, a.cog_fraction);
  a.section_width_m = n.Number("section_width_m", 0.05, 20.0, a.section_width_m);
  a.section_height_m = n.Number("section_height_m", 0.05, 20.0, a.section_height_m);
  n.Finish();
  return a;
}
}  // namespace

CraneParams LoadCraneParams(const config::Node& n, const Environment& env) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  CraneParams p;
  const std::vector<double> v =
      n.Numbers("pedestal_base_m", -500.0, 500.0, 3, 3, {p.p_OP.x(), p.p_OP.y(), p.p_OP.z()});
  p.p_OP = Vector3d(v[0], v[1], v[2]);
  p.slew_rad = n.Number("slew_deg", -360.0, 360.0, p.slew_rad / kDeg) * kDeg;
  p.pedestal_height_m = n.Number("pedestal_height_m", 0.5, 100.0, p.pedestal_height_m);
  p.pedestal_mass_kg = n.Number("pedestal_mass_t", 0.1, 5000.0, p.pedestal_mass_kg / 1e3) * 1e3;
  p.pedestal_radius_m = n.Number("pedestal_radius_m", 0.1, 20.0, p.pedestal_radius_m);
  p.boom_foot_offset_m = n.Number("boom_foot_offset_m", -20.0, 20.0, p.boom_foot_offset_m);
  p.lower = LoadArm(n.Section("lower_arm"), p.lower);
  p.upper = LoadArm(n.Section("upper_arm"), p.upper);
  p.del_step_s = n.Number("del_step_s", 1e-4, 0.05, p.del_step_s);
  p.constraint_tolerance = n.Number("constraint_tolerance", 1e-14, 1e-4, p.constraint_tolerance);
  p.gravity_mps2 = env.gravity_mps2;
  n.Finish();
  return p;
}

}  // namespace hils::sim::crane
