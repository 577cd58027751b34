// One plant step of the mechanics: barge + crane (DEL, multi-rate) -> tip motion -> rope ->
// manifold, with the winch paying rope in and out. The plant (sim/plant.h) runs exactly this.
//
// Multi-rate scheme (docs/mechanics.md): the vessel + crane DEL steps at H = crane.del_step_s
// (default 5 ms) while rope, manifold and winch step at the plant dt (1 ms), H = N dt.
// At the first plant step of each macro step [t_k, t_k + H] the DEL advances q_k -> q_{k+1}
// (Eq. 9 is explicit in Q_k) with gravity, buoyancy, the barge hydro force F(xi_k, xi_dot_k) and
// the rope force on the tip averaged over the previous macro step (the impulse the rope gave the
// hull then; a 5 ms lag on a 6,000 t hull). The N sub-steps see the tip linearly interpolated
// between t_k and t_{k+1}, p = p_k + (j/N)(p_{k+1} - p_k), with the secant velocity
// (p_{k+1} - p_k)/H, so position and velocity agree. The rope-load dynamics (periods > 3 s) and
// the hull (> 6 s) are far slower than H; tests compare H = 1, 5 and 10 ms here and in the plant.
// Sub-step j on [t, t + dt]: winch to t + dt under the rope tension of the last sub-step; rope
// with the tip at t + dt, the new payout and its rate, the load at t; manifold to t + dt.
//
// State layout: the DEL states at both ends of the macro step, the tip and xi there, the rope
// force summed over the current macro step, and the manifold, winch and rope at t. SI units.
#pragma once

#include <functional>

#include "sim/crane/crane.h"
#include "sim/manifold/manifold.h"
#include "sim/rope/rope.h"
#include "sim/winch/winch.h"

namespace hils::sim::crane {

/// Immutable composition of the mechanical plant.
struct CraneLoadParams {
  CraneModel crane;
  rope::RopeParams rope;
  manifold::ManifoldParams manifold;
  winch::WinchParams winch;
  double dt_s = 0.001;   ///< plant step
  int del_substeps = 5;  ///< plant steps per DEL step (crane.del_step_s / dt_s)
  double del_step_s() const { return del_substeps * dt_s; }
};

/// Checks that crane.del_step_s is an integer multiple of dt_s (throws std::invalid_argument).
CraneLoadParams MakeCraneLoadParams(const CraneModel& crane, const rope::RopeParams& rope,
                                    const manifold::ManifoldParams& manifold,
                                    const winch::WinchParams& winch, double dt_s);

struct CraneLoadState {
  long long step = 0;
  int substep = 0;     ///< plant steps done inside the current macro step (0 = DEL due)
  CraneState crane0;   ///< DEL state at the macro step's start t_k
  CraneState crane1;   ///< DEL state at its end t_{k+1}
  CraneStepWork work;  ///< the DEL step's scratch (no physics; not part of the state's meaning)
  Vector3d tip_p0 = Vector3d::Zero(), tip_p1 = Vector3d::Zero();  ///< tip at t_k, t_{k+1}
  Vector6d xi0 = Vector6d::Zero(), xi1 = Vector6d::Zero();        ///< xi at t_k, t_{k+1}
  Vector6d xi_dot1 = Vector6d::Zero();                            ///< xi_dot at t_{k+1}
  Vector3d f_tip_sum = Vector3d::Zero();  ///< rope force on the tip, summed this macro step
  Vector3d f_tip_avg = Vector3d::Zero();  ///< its mean over the last macro step (DEL input)
  // Everything below is at t = step * dt.
  Vector3d p_WT = Vector3d::Zero();  ///< crane tip position, world, m
  Vector3d v_WT = Vector3d::Zero();  ///< crane tip velocity (secant over the macro step), m/s
  Vector6d xi = Vector6d::Zero();    ///< vessel displacement (m, rad), interpolated
  manifold::ManifoldState manifold;
  winch::WinchState winch;
  rope::RopeOutput rope;
  long warnings = 0;           ///< numeric faults so far (DEL not converged, non-finite state)
  bool numeric_fault = false;  ///< a numeric fault happened (stays set)
  double max_residual = 0.0;   ///< largest DEL constraint residual so far
};

struct CraneLoadInputs {
  double valve_cmd = 0.0;  ///< [-1, 1], + = pay out (clamped)
  bool brake = false;      ///< winch drum brake
};

/// Barge hydro force about O (world axes) at (xi_k, xi_dot_k, t_k). Called once per DEL step.
using BargeForceFn =
    std::function<Vector6d(const Vector6d& xi, const Vector6d& xi_dot, double t_s)>;

/// At rest: xi = 0, manifold hanging at `depth_m` below the tip, rope tension = submerged
/// weight, winch holding. (For a level vessel build the barge with BalancedBarge using
/// static_tip_load_N = manifold::SubmergedWeight.)
CraneLoadState InitialCraneLoadState(const CraneLoadParams& p, double depth_m);

/// True when the next Step runs a DEL step (and so uses the barge force).
inline bool NeedsBargeForce(const CraneLoadState& s) { return s.substep == 0; }
/// Plant time of the state, s.
inline double Time(const CraneLoadParams& p, const CraneLoadState& s) { return s.step * p.dt_s; }
/// Fraction of the current macro step done: j / N, and 1 at its end (0 before the first step).
double MacroFraction(const CraneLoadParams& p, const CraneLoadState& s);

/// One plant step dt_s. `f_hydro` (the barge force at xi1, xi_dot1) is used only when
/// NeedsBargeForce(s).
void StepInPlace(const CraneLoadParams& p, CraneLoadState* s, const CraneLoadInputs& in,
                 const Vector6d& f_hydro);
CraneLoadState Step(const CraneLoadParams& p, const CraneLoadState& s, const CraneLoadInputs& in,
                    const Vector6d& f_hydro);
/// Same, calling `barge_force` when a DEL step is due.
CraneLoadState Step(const CraneLoadParams& p, const CraneLoadState& s, const CraneLoadInputs& in,
                    const BargeForceFn& barge_force);

/// Manifold depth below still water (m, + down) and its rate (m/s, + down).
inline double ManifoldDepth(const CraneLoadState& s) { return -s.manifold.p_WM.z(); }
inline double ManifoldDepthRate(const CraneLoadState& s) { return -s.manifold.v_WM.z(); }
/// Crane-tip heave: vertical displacement from the assembled position (m, + up).
inline double TipHeave(const CraneLoadParams& p, const CraneLoadState& s) {
  return s.p_WT.z() - p.crane.p_OT.z();
}
/// Rope speed (m/s, + = pay out).
inline double WinchRopeSpeed(const CraneLoadParams& p, const CraneLoadState& s) {
  return winch::RopeSpeed(p.winch, s.winch);
}

}  // namespace hils::sim::crane
