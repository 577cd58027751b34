#include "sim/crane/crane_load_system.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hils::sim::crane {

CraneLoadParams MakeCraneLoadParams(const CraneModel& crane, const rope::RopeParams& rope,
                                    const manifold::ManifoldParams& manifold,
                                    const winch::WinchParams& winch, double dt_s) {
  CraneLoadParams p;
  p.crane = crane;
  p.rope = rope;
  p.manifold = manifold;
  p.winch = winch;
  p.dt_s = dt_s;
  const double ratio = crane.crane.del_step_s / dt_s;
  p.del_substeps = static_cast<int>(std::lround(ratio));
  if (p.del_substeps < 1 || std::abs(ratio - p.del_substeps) > 1e-9 * ratio)
    throw std::invalid_argument(
        fmt::format("crane.del_step_s {} must be an integer multiple of the plant step {}",
                    crane.crane.del_step_s, dt_s));
  return p;
}

CraneLoadState InitialCraneLoadState(const CraneLoadParams& p, double depth_m) {
  CraneLoadState s;
  s.crane0 = s.crane1 = InitialCraneState(p.crane);
  s.p_WT = s.tip_p0 = s.tip_p1 = TipPosition(p.crane, s.crane1);
  s.xi = s.xi0 = s.xi1 = Xi(p.crane, s.crane1);
  s.xi_dot1 = XiDot(p.crane, s.crane1);
  s.manifold.p_WM = Vector3d(s.p_WT.x(), s.p_WT.y(), -depth_m);
  s.manifold.v_WM.setZero();
  // Static load: the rope carries the submerged weight, exactly.
  const double w = manifold::SubmergedWeight(p.manifold);
  const double length = rope::UnstretchedLengthFor(p.rope, s.p_WT.z() - s.manifold.p_WM.z(), w);
  s.winch = winch::HoldingState(p.winch, w, length);
  s.rope.tension_N = w;
  s.rope.f_tip_W = Vector3d(0, 0, -w);
  s.rope.f_load_W = Vector3d(0, 0, w);
  s.f_tip_avg = s.rope.f_tip_W;
  return s;
}

double MacroFraction(const CraneLoadParams& p, const CraneLoadState& s) {
  return (s.substep == 0 && s.step > 0) ? 1.0 : static_cast<double>(s.substep) / p.del_substeps;
}

namespace {

// The DEL step that opens a macro step: forces at t_k, the rope's averaged over the last one.
void StartMacroStep(const CraneLoadParams& p, CraneLoadState* s, const Vector6d& f_hydro) {
  s->crane0 = s->crane1;
  CraneInputs in;
  in.f_hydro = f_hydro;
  in.f_tip_W = s->f_tip_avg;
  StepInPlace(p.crane, &s->crane1, in, &s->work);  // crane1 == crane0 before: the step from t_k
  if (!s->crane1.mb.converged || !s->crane1.mb.q.allFinite()) {
    ++s->warnings;
    s->numeric_fault = true;
    if (!s->crane1.mb.q.allFinite()) s->crane1 = s->crane0;  // hold the last good pose
  }
  s->max_residual = std::max(s->max_residual, s->crane1.mb.residual);
  s->tip_p0 = s->tip_p1;
  s->tip_p1 = TipPosition(p.crane, s->crane1);
  s->xi0 = s->xi1;
  s->xi1 = Xi(p.crane, s->crane1);
  s->xi_dot1 = XiDot(p.crane, s->crane1);
  s->f_tip_sum.setZero();
}

}  // namespace

void StepInPlace(const CraneLoadParams& p, CraneLoadState* s, const CraneLoadInputs& in,
                 const Vector6d& f_hydro) {
  const double dt = p.dt_s;
  if (s->substep == 0) StartMacroStep(p, s, f_hydro);
  ++s->substep;
  const double alpha = static_cast<double>(s->substep) / p.del_substeps;
  s->p_WT = s->tip_p0 + alpha * (s->tip_p1 - s->tip_p0);
  s->v_WT = (s->tip_p1 - s->tip_p0) / p.del_step_s();
  s->xi = s->xi0 + alpha * (s->xi1 - s->xi0);

  winch::WinchInputs wi;
  wi.valve_cmd = std::clamp(in.valve_cmd, -1.0, 1.0);
  wi.brake = in.brake;
  wi.rope_tension_N = s->rope.tension_N;
  const double payout_before = s->winch.payout_m;
  s->winch = winch::Step(p.winch, s->winch, wi, dt);

  rope::RopeInputs ri;
  ri.p_WT = s->p_WT;
  ri.v_WT = s->v_WT;
  ri.p_WM = s->manifold.p_WM;
  ri.v_WM = s->manifold.v_WM;
  ri.length_m = s->winch.payout_m;
  ri.length_rate_mps = (s->winch.payout_m - payout_before) / dt;
  s->rope = rope::Evaluate(p.rope, ri);
  manifold::ManifoldInputs mi;
  mi.f_rope_W = s->rope.f_load_W;
  s->manifold = manifold::Step(p.manifold, s->manifold, mi, dt);
  if (!s->manifold.p_WM.allFinite()) {
    ++s->warnings;
    s->numeric_fault = true;
  }
  s->f_tip_sum += s->rope.f_tip_W;
  if (s->substep == p.del_substeps) {
    s->f_tip_avg = s->f_tip_sum / p.del_substeps;
    s->substep = 0;
  }
  ++s->step;
}

CraneLoadState Step(const CraneLoadParams& p, const CraneLoadState& s, const CraneLoadInputs& in,
                    const Vector6d& f_hydro) {
  CraneLoadState out = s;
  StepInPlace(p, &out, in, f_hydro);
  return out;
}

CraneLoadState Step(const CraneLoadParams& p, const CraneLoadState& s, const CraneLoadInputs& in,
                    const BargeForceFn& barge_force) {
  const Vector6d f =
      NeedsBargeForce(s) ? barge_force(s.xi1, s.xi_dot1, Time(p, s)) : Vector6d::Zero();
  return Step(p, s, in, f);
}

}  // namespace hils::sim::crane
