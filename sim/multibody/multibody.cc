#include "sim/multibody/multibody.h"

#include <cassert>
#include <cmath>

namespace hils::sim::multibody {

namespace {

// Two unit vectors perpendicular to n (unit).
void Perpendiculars(const Vector3d& n, Vector3d* t1, Vector3d* t2) {
  const Vector3d trial = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  *t1 = n.cross(trial).normalized();
  *t2 = n.cross(*t1);
}

// x = sum_k e_k q_b[3k..3k+2].
inline Vector3d EvalBody(const Vector4d& e, const double* qb) {
  return Vector3d(e[0] * qb[0] + e[1] * qb[3] + e[2] * qb[6] + e[3] * qb[9],
                  e[0] * qb[1] + e[1] * qb[4] + e[2] * qb[7] + e[3] * qb[10],
                  e[0] * qb[2] + e[1] * qb[5] + e[2] * qb[8] + e[3] * qb[11]);
}

// g_b[3k..] += e_k * f.
inline void ScatterBody(const Vector4d& e, const Vector3d& f, double* gb) {
  for (int k = 0; k < 4; ++k) {
    if (e[k] == 0.0) continue;
    gb[3 * k] += e[k] * f.x();
    gb[3 * k + 1] += e[k] * f.y();
    gb[3 * k + 2] += e[k] * f.z();
  }
}

inline Vector3d Eval(const BodyQuantity& x, const Eigen::VectorXd& q) {
  if (x.body < 0) return x.world;
  return EvalBody(x.e, q.data() + 12 * x.body);
}

// g += Phi_q(q)^T lambda, where xa, xb hold the constraint's quantities evaluated at q.
void ApplyJacobianT(const MultibodyParams& p, const std::vector<Vector3d>& xa,
                    const std::vector<Vector3d>& xb, const Eigen::VectorXd& lambda,
                    Eigen::VectorXd* g) {
  int row = 0;
  double* gd = g->data();
  for (size_t i = 0; i < p.constraints.size(); ++i) {
    const Constraint& c = p.constraints[i];
    if (c.kind == Constraint::Kind::kLinear) {
      const Vector3d l = lambda.segment<3>(row);
      if (c.a.body >= 0) ScatterBody(c.a.e, l, gd + 12 * c.a.body);
      if (c.b.body >= 0) ScatterBody(c.b.e, -l, gd + 12 * c.b.body);
      row += 3;
    } else {
      const double l = lambda[row];
      if (c.a.body >= 0) ScatterBody(c.a.e, l * xb[i], gd + 12 * c.a.body);
      if (c.b.body >= 0) ScatterBody(c.b.e, l * xa[i], gd + 12 * c.b.body);
      row += 1;
    }
  }
}

void EvaluateAll(const MultibodyParams& p, const Eigen::VectorXd& q, std::vector<Vector3d>* xa,
                 std::vector<Vector3d>* xb) {
  const size_t nc = p.constraints.size();
  xa->resize(nc);
  xb->resize(nc);
  for (size_t i = 0; i < nc; ++i) {
    (*xa)[i] = Eval(p.constraints[i].a, q);
    (*xb)[i] = Eval(p.constraints[i].b, q);
  }
}

// out = M^-1 g (block diagonal).
void ApplyInverseMass(const MultibodyParams& p, const Eigen::VectorXd& g, Eigen::VectorXd* out) {
  for (int b = 0; b < p.num_bodies; ++b) {
    out->segment<12>(12 * b).noalias() = p.inv_mass_blocks[b] * g.segment<12>(12 * b);
  }
}

// Residual and its max-norm.
double Residual(const MultibodyParams& p, const Eigen::VectorXd& q, Eigen::VectorXd* r) {
  int row = 0;
  double worst = 0.0;
  for (const Constraint& c : p.constraints) {
    const Vector3d xa = Eval(c.a, q);
    const Vector3d xb = Eval(c.b, q);
    if (c.kind == Constraint::Kind::kLinear) {
      const Vector3d d = xa - xb - c.c;
      r->segment<3>(row) = d;
      worst = std::max(worst, d.cwiseAbs().maxCoeff());
      row += 3;
    } else {
      const double d = xa.dot(xb) - c.c[0];
      (*r)[row] = d;
      worst = std::max(worst, std::abs(d));
      row += 1;
    }
  }
  return worst;
}

// Newton matrix A = Phi_q(q_eval) M^-1 Phi_q(q_k)^T of the multiplier equation, LU-factored.
std::shared_ptr<const SchurFactor> Factor(const MultibodyParams& p, const Eigen::VectorXd& q_k,
                                          const Eigen::VectorXd& q_eval) {
  const Eigen::MatrixXd Jk = ConstraintJacobian(p, q_k);
  Eigen::MatrixXd MinvJt(p.n(), p.num_rows);
  for (int b = 0; b < p.num_bodies; ++b) {
    MinvJt.middleRows<12>(12 * b).noalias() =
        p.inv_mass_blocks[b] * Jk.middleCols<12>(12 * b).transpose();
  }
  auto f = std::make_shared<SchurFactor>();
  f->lu.compute(ConstraintJacobian(p, q_eval) * MinvJt);
  f->inverse = f->lu.inverse();
  return f;
}

}  // namespace

Eigen::Matrix4d ReducedMassMatrix(const BodyInertia& in) {
  const double m = in.mass_kg;
  const Vector3d& c = in.p_BoBcm_B;
  const Matrix3d J =
      0.5 * in.I_Bcm_B.trace() * Matrix3d::Identity() - in.I_Bcm_B + m * c * c.transpose();
  Eigen::Matrix4d Mbar;
  Mbar(0, 0) = m;
  Mbar.block<1, 3>(0, 1) = m * c.transpose();
  Mbar.block<3, 1>(1, 0) = m * c;
  Mbar.block<3, 3>(1, 1) = J;
  return Mbar;
}

BodyQuantity PointOf(int body, const Vector3d& a_B) {
  BodyQuantity x;
  x.body = body;
  x.e << 1.0, a_B;
  return x;
}
BodyQuantity VectorOf(int body, const Vector3d& n_B) {
  BodyQuantity x;
  x.body = body;
  x.e << 0.0, n_B;
  return x;
}
BodyQuantity WorldConstant(const Vector3d& x_W) {
  BodyQuantity x;
  x.body = -1;
  x.world = x_W;
  return x;
}

int MultibodyBuilder::AddBody(const std::string& name, const BodyInertia& inertia,
                              const Vector3d& p_WBo, const Matrix3d& R_WB) {
  const int b = p_.num_bodies++;
  p_.body_names.push_back(name);
  p_.inertias.push_back(inertia);
  const Eigen::Matrix4d Mbar = ReducedMassMatrix(inertia);
  Matrix12d M = Matrix12d::Zero();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) M.block<3, 3>(3 * i, 3 * k) = Mbar(i, k) * Matrix3d::Identity();
  p_.mass_blocks.push_back(M);
  q0_.conservativeResize(12 * p_.num_bodies);
  q0_.segment<3>(12 * b) = p_WBo;
  q0_.segment<3>(12 * b + 3) = R_WB.col(0);
  q0_.segment<3>(12 * b + 6) = R_WB.col(1);
  q0_.segment<3>(12 * b + 9) = R_WB.col(2);
  // Rigid-body conditions: unit axes and mutual orthogonality.
  const Vector3d ax[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  for (int i = 0; i < 3; ++i) {
    Constraint c;
    c.kind = Constraint::Kind::kDot;
    c.a = VectorOf(b, ax[i]);
    c.b = VectorOf(b, ax[i]);
    c.c[0] = 1.0;
    c.name = name + ".unit" + std::to_string(i);
    AddConstraint(c);
  }
  for (int i = 0; i < 3; ++i) {
    Constraint c;
    c.kind = Constraint::Kind::kDot;
    c.a = VectorOf(b, ax[i]);
    c.b = VectorOf(b, ax[(i + 1) % 3]);
    c.name = name + ".ortho" + std::to_string(i);
    AddConstraint(c);
  }
  return b;
}

Matrix3d MultibodyBuilder::R_WB(int body) const { return BodyRotation(q0_, body); }

void MultibodyBuilder::AddMassBlock(int body, const Matrix12d& block) {
  p_.mass_blocks[body] += block;
}

void MultibodyBuilder::AddConstraint(const Constraint& c) {
  p_.constraints.push_back(c);
  p_.num_rows += c.rows();
}

void MultibodyBuilder::AddSpherical(int body, const Vector3d& a_B, int other, const Vector3d& a_C,
                                    const std::string& name) {
  Constraint c;
  c.kind = Constraint::Kind::kLinear;
  c.a = PointOf(body, a_B);
  c.b = other < 0 ? WorldConstant(a_C) : PointOf(other, a_C);
  c.name = name;
  AddConstraint(c);
}

namespace {
Vector3d LocalPoint(const MultibodyBuilder& b, int body, const Vector3d& p_W) {
  return body < 0 ? p_W : Vector3d(b.R_WB(body).transpose() * (p_W - b.p_WBo(body)));
}
BodyQuantity LocalVector(const MultibodyBuilder& b, int body, const Vector3d& n_W) {
  return body < 0 ? WorldConstant(n_W) : VectorOf(body, b.R_WB(body).transpose() * n_W);
}
}  // namespace

void MultibodyBuilder::AddRevolute(int body, int other, const Vector3d& p_WJ, const Vector3d& n_W,
                                   const std::string& name) {
  AddSpherical(body, LocalPoint(*this, body, p_WJ), other, LocalPoint(*this, other, p_WJ),
               name + ".point");
  const Vector3d n = n_W.normalized();
  Vector3d t1, t2;
  Perpendiculars(n, &t1, &t2);
  for (int i = 0; i < 2; ++i) {
    Constraint c;
    c.kind = Constraint::Kind::kDot;
    c.a = LocalVector(*this, body, n);
    c.b = LocalVector(*this, other, i == 0 ? t1 : t2);
    c.name = name + ".axis" + std::to_string(i);
    AddConstraint(c);
  }
}

void MultibodyBuilder::AddAngleLock(int body, int other, const Vector3d& n_W,
                                    const std::string& name) {
  Vector3d t1, t2;
  Perpendiculars(n_W.normalized(), &t1, &t2);
  Constraint c;
  c.kind = Constraint::Kind::kDot;
  c.a = LocalVector(*this, body, t1);
  c.b = LocalVector(*this, other, t2);
  c.name = name + ".lock";
  AddConstraint(c);
}

void MultibodyBuilder::AddWeld(int body, int other, const Vector3d& p_WJ, const std::string& name) {
  AddSpherical(body, LocalPoint(*this, body, p_WJ), other, LocalPoint(*this, other, p_WJ),
               name + ".point");
  const Vector3d ax[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  for (int i = 0; i < 3; ++i) {
    Constraint c;
    c.kind = Constraint::Kind::kDot;
    c.a = LocalVector(*this, body, ax[i]);
    c.b = LocalVector(*this, other, ax[(i + 1) % 3]);
    c.name = name + ".rot" + std::to_string(i);
    AddConstraint(c);
  }
}

MultibodyParams MultibodyBuilder::Build(double tolerance) const {
  MultibodyParams p = p_;
  p.tolerance = tolerance;
  p.inv_mass_blocks.clear();
  for (const Matrix12d& M : p.mass_blocks) p.inv_mass_blocks.push_back(M.inverse());
  return p;
}

Vector3d Evaluate(const BodyQuantity& x, const Eigen::VectorXd& q) { return Eval(x, q); }

Eigen::VectorXd ConstraintResidual(const MultibodyParams& p, const Eigen::VectorXd& q) {
  Eigen::VectorXd r(p.num_rows);
  Residual(p, q, &r);
  return r;
}

Eigen::MatrixXd ConstraintJacobian(const MultibodyParams& p, const Eigen::VectorXd& q) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.num_rows, p.n());
  int row = 0;
  for (const Constraint& c : p.constraints) {
    const Vector3d xa = Eval(c.a, q);
    const Vector3d xb = Eval(c.b, q);
    auto add = [&](const BodyQuantity& x, int r, const Vector3d& f) {
      if (x.body < 0) return;
      for (int k = 0; k < 4; ++k) J.block<1, 3>(r, 12 * x.body + 3 * k) += x.e[k] * f.transpose();
    };
    if (c.kind == Constraint::Kind::kLinear) {
      for (int j = 0; j < 3; ++j) {
        add(c.a, row + j, Vector3d::Unit(j));
        add(c.b, row + j, -Vector3d::Unit(j));
      }
      row += 3;
    } else {
      add(c.a, row, xb);
      add(c.b, row, xa);
      row += 1;
    }
  }
  return J;
}

void AddMoment(Eigen::VectorXd* Q, const Eigen::VectorXd& q, int body, const Vector3d& M_W) {
  for (int k = 1; k < 4; ++k) {
    const Vector3d axis = q.segment<3>(12 * body + 3 * k);
    Q->segment<3>(12 * body + 3 * k) += 0.5 * M_W.cross(axis);
  }
}

void AddGravity(const MultibodyParams& p, const Eigen::VectorXd& /*q*/, const Vector3d& g_W,
                Eigen::VectorXd* Q) {
  for (int b = 0; b < p.num_bodies; ++b) {
    AddPointForce(Q, b, p.inertias[b].p_BoBcm_B, p.inertias[b].mass_kg * g_W);
  }
}

MultibodyState InitialState(const MultibodyParams& p, const Eigen::VectorXd& q0) {
  MultibodyState s;
  s.q = q0;
  s.v_half = Eigen::VectorXd::Zero(p.n());
  s.a_prev = Eigen::VectorXd::Zero(p.n());
  s.lambda = Eigen::VectorXd::Zero(p.num_rows);
  s.residual = ConstraintResidual(p, q0).cwiseAbs().maxCoeff();
  return s;
}

void SetBodyVelocity(MultibodyState* s, int body, const Vector3d& v_WBo, const Vector3d& w_WB) {
  s->v_half.segment<3>(12 * body) = v_WBo;
  for (int k = 1; k < 4; ++k) {
    s->v_half.segment<3>(12 * body + 3 * k) =
        w_WB.cross(Vector3d(s->q.segment<3>(12 * body + 3 * k)));
  }
}

Eigen::VectorXd Velocity(const MultibodyState& s, double h_s) {
  return s.v_half + 0.5 * h_s * s.a_prev;
}

double KineticEnergy(const MultibodyParams& p, const Eigen::VectorXd& v) {
  double t = 0.0;
  for (int b = 0; b < p.num_bodies; ++b) {
    const Vector12d vb = v.segment<12>(12 * b);
    t += 0.5 * vb.dot(p.mass_blocks[b] * vb);
  }
  return t;
}

void StepInPlace(const MultibodyParams& p, MultibodyState* s, const Eigen::VectorXd& Q, double h_s,
                 StepWork* w) {
  assert(Q.size() == p.n());
  MultibodyState& st = *s;
  if (st.lambda.size() != p.num_rows) st.lambda = Eigen::VectorXd::Zero(p.num_rows);
  if (st.lambda_prev.size() != p.num_rows) st.lambda_prev = st.lambda;
  // Warm start: linear extrapolation of the multipliers.
  w->lambda_k1 = st.lambda;
  st.lambda = 2.0 * w->lambda_k1 - st.lambda_prev;
  const double h2 = h_s * h_s;
  // Constraint directions at q_k (fixed during the iteration: Eq. 9 uses Phi_q(q_k)).
  EvaluateAll(p, st.q, &w->xa, &w->xb);

  Eigen::VectorXd& g = w->g;
  Eigen::VectorXd& dq = w->dq;
  Eigen::VectorXd& q_new = w->q_new;
  g = Q;
  ApplyJacobianT(p, w->xa, w->xb, st.lambda, &g);
  dq.resize(p.n());
  ApplyInverseMass(p, g, &dq);
  q_new = st.q + h_s * st.v_half + h2 * dq;
  if (!st.factor || st.refactor_next) {
    st.factor = Factor(p, st.q, q_new);
    st.refactor_next = false;
    ++st.refactor_count;
  }
  Eigen::VectorXd& r = w->r;
  Eigen::VectorXd& dl = w->dl;
  r.resize(p.num_rows);
  dl.resize(p.num_rows);
  int it = 0, refactors = 0;
  double res = Residual(p, q_new, &r);
  while (res > p.tolerance && it < p.max_iterations) {
    dl.noalias() =
        st.factor->inverse * r;  // dq = -M^-1 Phi_q(q_k)^T A^-1 Phi, dlambda = -A^-1 Phi / h^2
    g.setZero();
    ApplyJacobianT(p, w->xa, w->xb, dl, &g);
    ApplyInverseMass(p, g, &dq);
    q_new -= dq;
    st.lambda -= dl / h2;
    ++it;
    const double prev_res = res;
    res = Residual(p, q_new, &r);
    // Slow or diverging quasi-Newton: refactor the exact Newton matrix at the current iterate.
    if (res > p.refactor_ratio * prev_res && refactors < 3) {
      st.factor = Factor(p, st.q, q_new);
      ++st.refactor_count;
      ++refactors;
    }
  }
  st.lambda_prev.swap(w->lambda_k1);
  st.converged = res <= p.tolerance;
  st.iterations = it;
  st.residual = res;
  st.refactor_next = it > p.refactor_after_iterations || !st.converged;
  dq = (q_new - st.q) / h_s;  // v_half at t + h
  st.a_prev = (dq - st.v_half) / h_s;
  st.v_half.swap(dq);
  st.q.swap(q_new);
  st.t_s += h_s;
  ++st.steps;
}

MultibodyState Step(const MultibodyParams& p, const MultibodyState& s, const Eigen::VectorXd& Q,
                    double h_s) {
  MultibodyState out = s;
  StepWork work;
  StepInPlace(p, &out, Q, h_s, &work);
  return out;
}

}  // namespace hils::sim::multibody
