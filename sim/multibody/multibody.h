// Rigid multibody dynamics in natural (fully Cartesian) coordinates, integrated with the discrete
// Euler-Lagrange (DEL) scheme with constraint multipliers of the paper (Zhao, Roh & Ham, Eq. 9).
//
// Coordinates (Garcia de Jalon & Bayo, "Kinematic and Dynamic Simulation of Multibody Systems",
// 1994, ch. 2-3): each body b carries q_b = [r; u; v; w] (12 x 1, m and 1): r is the world position
// of the body origin Bo, u, v, w the world components of the body x, y, z axes. A body-fixed
// point with body coordinates a = (a1, a2, a3) is at p = r + a1 u + a2 v + a3 w = C(e) q_b with
// e = [1, a1, a2, a3] and C(e) = e^T (x) I3; a body-fixed vector n is D(n) q_b, e = [0, n].
// Kinetic energy T = 1/2 qdot^T M qdot with the CONSTANT mass matrix
//   M_b = Mbar (x) I3,  Mbar = [[m, m c^T], [m c, J]],  J = tr(I_G)/2 * 1 - I_G + m c c^T,
// c = centre of mass (body frame), I_G = inertia about the centre of mass (body frame).
// Extra constant blocks (e.g. the barge's H^T A_inf H) may be added to M.
//
// Constraints Phi(q) = 0 are of two kinds, which cover rigid bodies (u.u = 1, u.v = 0, ...),
// spherical, revolute, weld and joint-angle locks:
//   linear: x_A - x_B - c = 0 (3 rows),  dot: x_A . x_B - c = 0 (1 row),
// where x_A, x_B are body-fixed points/vectors C(e) q_b, or constants (ground).
//
// Integration (paper Eq. 9; Marsden & West, Acta Numerica 2001, SHAKE form):
//   M (q_{k+1} - 2 q_k + q_{k-1}) / h^2 = Q_k + Phi_q(q_k)^T lambda_k,   Phi(q_{k+1}) = 0.
// The multiplier equation is solved by quasi-Newton iteration on lambda, warm-started by linear
// extrapolation of the previous multipliers, with a reused LU factor of the Newton matrix A =
// Phi_q(q_{k+1}) M^-1 Phi_q(q_k)^T (the Schur complement); A is refactored at the current iterate
// only when the contraction per iteration is worse than refactor_ratio, until max|Phi(q_{k+1})| <
// tol. The residual reached is reported in the state.
//
// State: q_k (n), v_half = (q_k - q_{k-1}) / h (n, m/s and 1/s), a_prev = (v_half_k - v_half_{k-1})
// / h (n); the velocity estimate at t_k is v_half + h/2 a_prev (second order).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace hils::sim::multibody {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

/// Mass properties of a rigid body in its own frame.
struct BodyInertia {
  double mass_kg = 0.0;
  Vector3d p_BoBcm_B = Vector3d::Zero();  ///< centre of mass from body origin, body frame, m
  Matrix3d I_Bcm_B = Matrix3d::Zero();    ///< inertia about the centre of mass, body frame, kg m^2
};

/// 4 x 4 reduced mass matrix Mbar (M_b = Mbar (x) I3) of one body.
Eigen::Matrix4d ReducedMassMatrix(const BodyInertia& inertia);

/// A body-fixed point (is_point) or vector, or a world constant when body < 0.
struct BodyQuantity {
  int body = -1;                      ///< body index; -1 = world constant
  Vector4d e = Vector4d::Zero();      ///< [1, a] for a point, [0, n] for a vector
  Vector3d world = Vector3d::Zero();  ///< value when body < 0
};
BodyQuantity PointOf(int body, const Vector3d& a_B);
BodyQuantity VectorOf(int body, const Vector3d& n_B);
BodyQuantity WorldConstant(const Vector3d& x_W);

/// One constraint: kLinear gives 3 rows x_A - x_B - c = 0, kDot one row x_A . x_B - c = 0.
struct Constraint {
  enum class Kind { kLinear, kDot } kind = Kind::kDot;
  BodyQuantity a, b;
  Vector3d c = Vector3d::Zero();  ///< kLinear offset; kDot uses c[0]
  std::string name;
  int rows() const { return kind == Kind::kLinear ? 3 : 1; }
};

/// Immutable system description: bodies, constant mass matrix, constraints, solver settings.
struct MultibodyParams {
  int num_bodies = 0;
  std::vector<std::string> body_names;
  std::vector<BodyInertia> inertias;
  std::vector<Matrix12d> mass_blocks;      ///< M_b per body (12 x 12), kg, kg m, kg m^2
  std::vector<Matrix12d> inv_mass_blocks;  ///< M_b^-1
  std::vector<Constraint> constraints;
  int num_rows = 0;          ///< total constraint rows m
  double tolerance = 1e-11;  ///< max |Phi| to accept, m or 1
  int max_iterations = 30;
  int refactor_after_iterations = 6;  ///< refactor next step if a step needs more
  double refactor_ratio = 0.5;  ///< refactor now if |Phi| falls by less than this per iteration
  int n() const { return 12 * num_bodies; }
};

/// Cached LU factor of the multiplier Newton matrix A = Phi_q(q_{k+1}) M^-1 Phi_q(q_k)^T
/// (immutable once built, shared by state copies, reused across steps).
struct SchurFactor {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::MatrixXd inverse;  ///< A^-1 from the LU (one mat-vec per iteration)
};

/// Dynamic state (see the header comment for the layout).
struct MultibodyState {
  double t_s = 0.0;
  Eigen::VectorXd q;            ///< coordinates q_k (n)
  Eigen::VectorXd v_half;       ///< (q_k - q_{k-1}) / h (n)
  Eigen::VectorXd a_prev;       ///< last discrete acceleration (n)
  Eigen::VectorXd lambda;       ///< last multipliers (m), N or N/m
  Eigen::VectorXd lambda_prev;  ///< multipliers of the step before (warm-start extrapolation)
  std::shared_ptr<const SchurFactor> factor;
  bool refactor_next = true;
  int iterations = 0;     ///< quasi-Newton iterations of the last step
  double residual = 0.0;  ///< max |Phi(q)| after the last step
  long refactor_count = 0;
  long steps = 0;
  bool converged = true;  ///< false if the last step hit max_iterations (numeric fault)
};

/// Builds MultibodyParams: bodies at an initial (assembled) pose, joints computed from it.
class MultibodyBuilder {
 public:
  /// Adds a body with its initial world pose; returns its index. Adds its 6 rigid-body rows.
  int AddBody(const std::string& name, const BodyInertia& inertia, const Vector3d& p_WBo,
              const Matrix3d& R_WB);
  /// Adds a constant 12 x 12 block to body's mass matrix (e.g. H^T A_inf H).
  void AddMassBlock(int body, const Matrix12d& block);
  /// Point a_B of `body` coincides with point a_C of `other` (other < 0: with world point a_C).
  void AddSpherical(int body, const Vector3d& a_B, int other, const Vector3d& a_C,
                    const std::string& name);
  /// Spherical at world point p_WJ plus axis n_W (world, at assembly) shared by both bodies.
  void AddRevolute(int body, int other, const Vector3d& p_WJ, const Vector3d& n_W,
                   const std::string& name);
  /// Locks the revolute angle about n_W at its assembled value (1 row).
  void AddAngleLock(int body, int other, const Vector3d& n_W, const std::string& name);
  /// Rigid connection at world point p_WJ at the assembled relative pose (6 rows).
  void AddWeld(int body, int other, const Vector3d& p_WJ, const std::string& name);
  void AddConstraint(const Constraint& c);

  /// Initial coordinates q_0.
  const Eigen::VectorXd& q0() const { return q0_; }
  MultibodyParams Build(double tolerance = 1e-11) const;

  // Assembled pose of a body (world).
  Vector3d p_WBo(int body) const { return q0_.segment<3>(12 * body); }
  Matrix3d R_WB(int body) const;

 private:
  MultibodyParams p_;
  Eigen::VectorXd q0_;
};

/// World value of a body quantity at q.
Vector3d Evaluate(const BodyQuantity& x, const Eigen::VectorXd& q);
/// Constraint values Phi(q) (m x 1).
Eigen::VectorXd ConstraintResidual(const MultibodyParams& p, const Eigen::VectorXd& q);
/// Dense Jacobian Phi_q(q) (m x n).
Eigen::MatrixXd ConstraintJacobian(const MultibodyParams& p, const Eigen::VectorXd& q);

/// World position of body-fixed point a_B.
inline Vector3d PointPosition(const Eigen::VectorXd& q, int body, const Vector3d& a_B) {
  const auto qb = q.segment<12>(12 * body);
  return qb.segment<3>(0) + a_B.x() * qb.segment<3>(3) + a_B.y() * qb.segment<3>(6) +
         a_B.z() * qb.segment<3>(9);
}
/// Rotation matrix [u v w] of a body (not re-orthonormalised).
inline Matrix3d BodyRotation(const Eigen::VectorXd& q, int body) {
  Matrix3d R;
  R.col(0) = q.segment<3>(12 * body + 3);
  R.col(1) = q.segment<3>(12 * body + 6);
  R.col(2) = q.segment<3>(12 * body + 9);
  return R;
}
/// Adds the generalised force of world force F_W at body point a_B: Q_b += C(a)^T F.
inline void AddPointForce(Eigen::VectorXd* Q, int body, const Vector3d& a_B, const Vector3d& F_W) {
  auto Qb = Q->segment<12>(12 * body);
  Qb.segment<3>(0) += F_W;
  Qb.segment<3>(3) += a_B.x() * F_W;
  Qb.segment<3>(6) += a_B.y() * F_W;
  Qb.segment<3>(9) += a_B.z() * F_W;
}
/// Adds the generalised force of a world moment M_W on a body: Q_u = 1/2 M x u, etc.
void AddMoment(Eigen::VectorXd* Q, const Eigen::VectorXd& q, int body, const Vector3d& M_W);
/// Adds gravity m g at every body's centre of mass (g_W e.g. (0, 0, -9.81)).
void AddGravity(const MultibodyParams& p, const Eigen::VectorXd& q, const Vector3d& g_W,
                Eigen::VectorXd* Q);

/// Initial state at q0 with zero velocity.
MultibodyState InitialState(const MultibodyParams& p, const Eigen::VectorXd& q0);
/// Sets body velocity (origin velocity v_WBo and angular velocity w_WB) in the state.
void SetBodyVelocity(MultibodyState* s, int body, const Vector3d& v_WBo, const Vector3d& w_WB);
/// Velocity estimate at t_k: v_half + h/2 a_prev (n).
Eigen::VectorXd Velocity(const MultibodyState& s, double h_s);
/// Kinetic energy 1/2 v^T M v.
double KineticEnergy(const MultibodyParams& p, const Eigen::VectorXd& v);

/// One DEL step of size h_s with generalised force Q_k (n) evaluated at the state's q_k.
MultibodyState Step(const MultibodyParams& p, const MultibodyState& s, const Eigen::VectorXd& Q,
                    double h_s);

/// Scratch vectors of a step (no physics: sized on first use, so a step in place allocates
/// nothing once warm).
struct StepWork {
  Eigen::VectorXd g, dq, q_new, r, dl, lambda_k1;
  std::vector<Vector3d> xa, xb;
};

/// The same step in place: *s becomes the state at t + h_s, equal to Step's to the bit.
void StepInPlace(const MultibodyParams& p, MultibodyState* s, const Eigen::VectorXd& Q, double h_s,
                 StepWork* work);

}  // namespace hils::sim::multibody
