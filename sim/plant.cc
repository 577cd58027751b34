#include "sim/plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/crane/crane.h"
#include "sim/hydro/hydro_database.h"
#include "sim/hydro/vessel_hydro.h"
#include "sim/manifold/manifold.h"
#include "sim/rope/rope.h"
#include "sim/sensors/sensors.h"
#include "sim/waves/sea.h"
#include "sim/winch/winch.h"

namespace hils::sim {

using Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Plant::Impl {
  Scenario sc;
  // Immutable models.
  std::shared_ptr<const hydro::HydroDatabase> db;
  waves::Sea sea;
  hydro::VesselHydroParams hydro;
  crane::CraneModel crane;
  double static_tension_N = 0.0;
  int crane_ratio = 1;  // plant steps per DEL step (multi-rate)
  double crane_dt_s = 0.0;
  Vector3d tip_rest_W = Vector3d::Zero();
  // State.
  hydro::VesselHydroState hydro_state;
  crane::CraneState crane_state;  // at the start of the current DEL interval
  crane::CraneState crane_next;   // at its end
  Vector3d tip0 = Vector3d::Zero(), tip1 = Vector3d::Zero();
  Vector6d xi0 = Vector6d::Zero(), xi1 = Vector6d::Zero(),
           xi_dot1 = Vector6d::Zero();  // xi at the interval's ends
  Vector3d f_tip_sum = Vector3d::Zero(), f_tip_avg = Vector3d::Zero();
  double wave0 = 0.0, wave1 = 0.0;
  int sub = 0;  // plant steps done in the current DEL interval
  manifold::ManifoldState load;
  winch::WinchState winch;
  rope::RopeOutput rope_out;
  SensorState sensor_state;
  long step_count = 0;
  double ref_depth_m = 0.0;
  double last_target_m = 0.0;
  PlantCommand last_cmd;
  long warnings = 0;
  double max_residual = 0.0;
  bool numeric_fault = false;
  SignalFrame truth{}, measured{};
  SceneInfo scene;

  explicit Impl(const Scenario& s);
  void StartInterval();
  void Substep(const PlantCommand& cmd);
  void UpdateSignals();
};

Plant::Impl::Impl(const Scenario& s) : sc(s) {
  const double dt = sc.step_s;
  crane_ratio = std::max(1, static_cast<int>(std::lround(sc.crane.del_step_s / dt)));
  crane_dt_s = crane_ratio * dt;
  crane::CraneParams cp = sc.crane;
  cp.del_step_s = crane_dt_s;

  sea = waves::MakeSea(sc.sea, sc.seed);

  const VesselModel vm = BuildVesselModel(sc);
  db = vm.db;
  static_tension_N = vm.static_tension_N;
  crane = crane::BuildCrane(cp, vm.barge);
  const hydro::FrequencyDomainMassModel& fd = vm.mass;
  hydro = hydro::MakeVesselHydroParams(db, fd, sea, crane_dt_s, sc.vessel);
  hydro_state = hydro::InitialVesselHydroState(hydro);
  crane_state = crane::InitialCraneState(crane);
  crane_next = crane_state;

  // Manifold directly below the tip at the target depth, in static equilibrium.
  tip_rest_W = crane::TipPosition(crane, crane_state);
  tip0 = tip1 = tip_rest_W;
  xi0 = xi1 = crane::Xi(crane, crane_state);
  xi_dot1 = crane::XiDot(crane, crane_state);
  wave0 = wave1 = hydro::WaveElevationAtOrigin(hydro, hydro_state);
  load.p_WM = Vector3d(tip_rest_W.x(), tip_rest_W.y(), -sc.operation.target_depth_m);
  load.v_WM.setZero();
  const double d = tip_rest_W.z() - load.p_WM.z();
  const double length = rope::UnstretchedLengthFor(sc.rope, d, static_tension_N);
  winch = winch::HoldingState(sc.winch, static_tension_N, length);
  rope_out.tension_N = static_tension_N;
  rope_out.f_tip_W = Vector3d(0, 0, -static_tension_N);
  f_tip_avg = rope_out.f_tip_W;

  ref_depth_m = last_target_m = sc.operation.target_depth_m;
  last_cmd.target_depth_m = sc.operation.target_depth_m;
  sensor_state = InitSensors(sc.sensors, dt);
  UpdateSignals();

  scene.hull_length_m = sc.vessel.osv.length_m;
  scene.hull_beam_m = sc.vessel.osv.beam_m;
  scene.hull_depth_m = sc.vessel.osv.depth_m;
  scene.hull_draft_m = sc.vessel.osv.draft_m;
  scene.crane_slew_rad = sc.crane.slew_rad;
  scene.lower_arm_rad = sc.crane.lower.elevation_rad;
  scene.upper_arm_rad = sc.crane.upper.elevation_rad;
  scene.pedestal_radius_m = sc.crane.pedestal_radius_m;
  scene.manifold_length_m = sc.manifold.length_m;
  scene.manifold_width_m = sc.manifold.width_m;
  scene.manifold_height_m = sc.manifold.height_m;
  scene.sea = sea;
}

void Plant::Impl::StartInterval() {
  // The new interval starts where the last one ended: its pose, xi and tip are already known.
  crane_state = crane_next;
  const Vector6d xi = xi1;
  const Vector6d xi_dot = xi_dot1;
  crane::CraneInputs in;
  in.f_hydro = hydro::HydroForce(hydro, hydro_state, xi, xi_dot);
  in.f_tip_W = f_tip_avg;  // rope force of the last interval (5 ms lag on a 6,000 t hull)
  wave0 = wave1;
  crane_next = crane::Step(crane, crane_state, in);
  hydro::StepInPlace(hydro, &hydro_state, xi_dot, crane_dt_s);
  wave1 = hydro::WaveElevationAtOrigin(hydro, hydro_state);
  if (!crane_next.mb.converged || !crane_next.mb.q.allFinite()) {
    ++warnings;
    numeric_fault = true;
    if (!crane_next.mb.q.allFinite()) crane_next = crane_state;  // hold the last good pose
  }
  max_residual = std::max(max_residual, crane_next.mb.residual);
  tip0 = tip1;
  tip1 = crane::TipPosition(crane, crane_next);
  xi0 = xi;
  xi1 = crane::Xi(crane, crane_next);
  xi_dot1 = crane::XiDot(crane, crane_next);
  f_tip_sum.setZero();
}

void Plant::Impl::Substep(const PlantCommand& cmd) {
  const double dt = sc.step_s;
  if (sub == 0) StartInterval();
  ++sub;
  const double alpha = static_cast<double>(sub) / crane_ratio;
  const Vector3d tip = tip0 + alpha * (tip1 - tip0);
  const Vector3d v_tip = (tip1 - tip0) / crane_dt_s;

  winch::WinchInputs wi;
  const bool safe = cmd.safe_state;
  wi.valve_cmd = safe ? 0.0 : std::clamp(cmd.valve_cmd, -1.0, 1.0);
  wi.brake = safe || cmd.brake;
  wi.rope_tension_N = rope_out.tension_N;
  const double payout_before = winch.payout_m;
  winch = winch::Step(sc.winch, winch, wi, dt);
  const double payout_rate = (winch.payout_m - payout_before) / dt;

  rope::RopeInputs ri;
  ri.p_WT = tip;
  ri.v_WT = v_tip;
  ri.p_WM = load.p_WM;
  ri.v_WM = load.v_WM;
  ri.length_m = winch.payout_m;
  ri.length_rate_mps = payout_rate;
  rope_out = rope::Evaluate(sc.rope, ri);
  manifold::ManifoldInputs mi;
  mi.f_rope_W = rope_out.f_load_W;
  load = manifold::Step(sc.manifold, load, mi, dt);
  if (!load.p_WM.allFinite()) {
    ++warnings;
    numeric_fault = true;
  }
  f_tip_sum += rope_out.f_tip_W;
  if (sub == crane_ratio) {
    f_tip_avg = f_tip_sum / crane_ratio;
    sub = 0;
  }

  // Reference depth: target plus the integrated lowering speed; restarts on a new target.
  if (cmd.target_depth_m != last_target_m) {
    last_target_m = cmd.target_depth_m;
    ref_depth_m = cmd.target_depth_m;
  }
  ref_depth_m += cmd.lowering_speed_mps * dt;
  last_cmd = cmd;
  ++step_count;
  UpdateSignals();
}

void Plant::Impl::UpdateSignals() {
  // At the end of a DEL interval (sub wrapped to 0) the state is at tip1/xi1.
  const double alpha = (sub == 0 && step_count > 0) ? 1.0 : static_cast<double>(sub) / crane_ratio;
  const Vector6d xi = xi0 + alpha * (xi1 - xi0);
  const Vector3d tip = tip0 + alpha * (tip1 - tip0);
  const Vector3d v_tip =
      sub == 0 && step_count == 0 ? Vector3d::Zero().eval() : ((tip1 - tip0) / crane_dt_s).eval();
  SignalFrame& f = truth;
  At(f, Signal::kSimTime) = step_count * sc.step_s;
  At(f, Signal::kManifoldDepth) = -load.p_WM.z();
  At(f, Signal::kManifoldVelocity) = -load.v_WM.z();
  At(f, Signal::kTargetDepth) = last_cmd.target_depth_m;
  At(f, Signal::kLoweringSpeed) = last_cmd.lowering_speed_mps;
  At(f, Signal::kValveCmd) = last_cmd.safe_state ? 0.0 : std::clamp(last_cmd.valve_cmd, -1.0, 1.0);
  At(f, Signal::kVesselHeave) = xi(2);
  At(f, Signal::kVesselRoll) = xi(3);
  At(f, Signal::kVesselPitch) = xi(4);
  At(f, Signal::kTipHeave) = tip.z() - tip_rest_W.z();
  At(f, Signal::kTipHeaveVelocity) = v_tip.z();
  At(f, Signal::kRopePayout) = winch.payout_m;
  At(f, Signal::kRopeTension) = rope_out.tension_N;
  At(f, Signal::kWinchSpeed) = winch::RopeSpeed(sc.winch, winch);
  uint32_t status = 0;
  if (rope_out.slack) status |= kStatusRopeSlack;
  if (winch.at_limit) status |= kStatusWinchAtLimit;
  if (last_cmd.safe_state) status |= kStatusSafeState;
  if (numeric_fault) status |= kStatusNumericFault;
  At(f, Signal::kPlantStatus) = status;
  At(f, Signal::kSampleId) = static_cast<double>(step_count);
  At(f, Signal::kWaveElevation) = wave0 + alpha * (wave1 - wave0);
  At(f, Signal::kLoadPressure) = winch.pressure_Pa;
  At(f, Signal::kReferenceDepth) = ref_depth_m;
  measured = SampleSensors(sc.sensors, sensor_state, truth);
}

VesselModel BuildVesselModel(const Scenario& sc) {
  VesselModel vm;
  vm.db = hydro::BuildHydroDatabase(sc.vessel);
  const hydro::HydroDatabase& dbr = *vm.db;
  crane::CraneParams cp = sc.crane;
  // Static load: the manifold hangs fully submerged, so the rope carries its submerged weight.
  vm.static_tension_N = manifold::SubmergedWeight(sc.manifold);
  // Hull + crane: hull mass properties that float the ship level at the design draft with the
  // load hanging from the tip (all weights above the centre of buoyancy).
  const hydro::FrequencyDomainMassModel hull = hydro::HullMassModel(dbr);
  crane::ShipLoading ship;
  ship.displacement_kg = dbr.rho_kg_m3 * dbr.volume_m3;
  ship.p_OB = dbr.p_OB;
  ship.z_G_m = hull.p_OG.z();
  ship.gravity_mps2 = dbr.g_m_s2;
  ship.static_tip_load_N = vm.static_tension_N;
  ship.a_inf = dbr.a_inf;
  {
    // Radii of gyration of the loaded ship from the database's own rigid-body matrix about O:
    // I_G = I_O + m S(r)^2 (Fossen eq. 3.44 inverted).
    const double m = hull.mass_kg;
    const Vector3d r = hull.p_OG;
    Eigen::Matrix3d S;
    S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    const Eigen::Matrix3d I_G = hull.m_rb.block<3, 3>(3, 3) + m * S * S;
    ship.radii_of_gyration_m = (I_G.diagonal() / m).cwiseSqrt();
  }
  vm.barge = crane::BalancedBarge(cp, ship);
  // Frequency-domain model of this loading: hull + crane rigid mass, load weight at the tip.
  hydro::FrequencyDomainMassModel& fd = vm.mass;
  const double m_crane = crane::CraneMass(cp);
  fd.m_rb = hydro::RigidBodyMassMatrix(vm.barge.mass_kg, vm.barge.p_OG, vm.barge.I_G) +
            crane::CraneRigidBodyMass(cp);
  fd.mass_kg = vm.barge.mass_kg + m_crane;
  // Combined CoG from the first moments in the rigid-body matrix: M(0:3, 3:6) = -m S(r_G).
  fd.p_OG = Vector3d(fd.m_rb(1, 5), fd.m_rb(2, 3), fd.m_rb(0, 4)) / fd.mass_kg;
  fd.c_extra = hydro::PointWeightRestoring(vm.static_tension_N, crane::TipInVesselFrame(cp));
  if (sc.vessel.roll_damping_ratio > 0) {
    fd.b_visc(3, 3) = hydro::CriticalRollDamping(dbr, fd, sc.vessel.roll_damping_ratio);
  }
  vm.p_OT = crane::TipInVesselFrame(cp);
  // At rest the load hangs below the tip at the target depth; rope length from Eq. 12.
  const double d = vm.p_OT.z() + sc.operation.target_depth_m;
  vm.rope_length_m = rope::UnstretchedLengthFor(sc.rope, d, vm.static_tension_N);
  const auto& mp = sc.manifold;
  vm.load_mass_kg = Vector3d(mp.mass_kg + mp.added_mass_x_kg, mp.mass_kg + mp.added_mass_y_kg,
                             mp.mass_kg + mp.added_mass_z_kg);
  return vm;
}

CoupledRao SolveCoupledRao(const Scenario& sc, const VesselModel& vm, double w, double beta) {
  using cd = std::complex<double>;
  using Matrix6cd = Eigen::Matrix<cd, 6, 6>;
  const Vector3d& p = vm.p_OT;
  // Tip displacement along each world axis: dp = xi_t + theta x p.
  Eigen::Matrix<double, 3, 6> j = Eigen::Matrix<double, 3, 6>::Zero();
  j.block<3, 3>(0, 0).setIdentity();
  j(0, 4) = p.z();
  j(0, 5) = -p.y();
  j(1, 3) = -p.z();
  j(1, 5) = p.x();
  j(2, 3) = p.y();
  j(2, 4) = -p.x();
  const cd iw(0.0, w);
  const double k_axial = sc.rope.ea_N / vm.rope_length_m;
  const cd kz = k_axial * (1.0 + iw * sc.rope.damping_beta_s);
  const double k_pend = vm.static_tension_N / vm.rope_length_m;
  const cd k[3] = {k_pend, k_pend, kz};
  cd m_dyn[3];
  Matrix6cd m_load = Matrix6cd::Zero();
  for (int i = 0; i < 3; ++i) {
    const double m = vm.load_mass_kg(i);
    m_dyn[i] = k[i] * m / (k[i] - w * w * m);
    m_load += m_dyn[i] * (j.row(i).transpose() * j.row(i)).cast<cd>();
  }
  hydro::Matrix6d a, b;
  hydro::InterpolateRadiation(*vm.db, w, &a, &b);
  // The DP station-keeping spring/damper (surge, sway, yaw) the time domain applies in
  // hydro::HydroForce, from the same mass model (zero when vessel.station_keeping_period_s = 0).
  hydro::Matrix6d c_dp, b_dp;
  hydro::StationKeeping(*vm.db, vm.mass, sc.vessel, &c_dp, &b_dp);
  const hydro::Matrix6d c = hydro::FullRestoring(*vm.db, vm.mass) + c_dp;
  const Matrix6cd z = (-w * w * (vm.mass.m_rb + a) + c).cast<cd>() - w * w * m_load +
                      iw * (b + vm.mass.b_visc + b_dp).cast<cd>();
  CoupledRao out;
  out.xi = z.fullPivLu().solve(hydro::InterpolateExcitation(*vm.db, w, beta));
  out.tip_heave = (j.row(2).cast<cd>() * out.xi)(0);
  out.load_heave = kz / (kz - w * w * vm.load_mass_kg.z()) * out.tip_heave;
  return out;
}

Plant::Plant(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
Plant::~Plant() = default;
double Plant::dt_s() const { return impl_->sc.step_s; }
void Plant::Step(const PlantCommand& cmd) { impl_->Substep(cmd); }
SignalFrame Plant::Sample() const { return impl_->measured; }
double Plant::initial_target_depth_m() const { return impl_->sc.operation.target_depth_m; }
double Plant::initial_lowering_speed_mps() const { return impl_->sc.operation.lowering_speed_mps; }
long Plant::warnings() const { return impl_->warnings; }
const SceneInfo* Plant::scene_info() const { return &impl_->scene; }

bool Plant::SampleScene(SceneFrame* out) const {
  const Impl& m = *impl_;
  // The multibody pose inside the current DEL interval, interpolated like the tip the rope sees.
  const double alpha =
      (m.sub == 0 && m.step_count > 0) ? 1.0 : static_cast<double>(m.sub) / m.crane_ratio;
  const Eigen::VectorXd q = m.crane_state.mb.q + alpha * (m.crane_next.mb.q - m.crane_state.mb.q);
  const crane::CraneModel& c = m.crane;
  const Eigen::Matrix3d R = multibody::BodyRotation(q, c.barge_body);
  const Vector3d o = multibody::PointPosition(q, c.barge_body, Vector3d::Zero());
  out->t_s = At(m.truth, Signal::kSimTime);
  // Z-Y-X (yaw, pitch, roll) angles of the hull's rotation matrix.
  out->vessel_pose = {o.x(),
                      o.y(),
                      o.z(),
                      std::atan2(R(2, 1), R(2, 2)),
                      std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                      std::atan2(R(1, 0), R(0, 0))};
  const Vector3d points[5] = {
      multibody::PointPosition(q, c.pedestal_body, Vector3d::Zero()),
      multibody::PointPosition(q, c.pedestal_body, Vector3d(0, 0, c.crane.pedestal_height_m)),
      multibody::PointPosition(q, c.lower_body, Vector3d::Zero()),
      multibody::PointPosition(q, c.upper_body, Vector3d::Zero()),
      multibody::PointPosition(q, c.upper_body, c.p_tip_upper)};
  for (int i = 0; i < 5; ++i) out->crane_points[i] = {points[i].x(), points[i].y(), points[i].z()};
  out->manifold = {m.load.p_WM.x(), m.load.p_WM.y(), m.load.p_WM.z()};
  return true;
}
const SignalFrame& Plant::truth() const { return impl_->truth; }
double Plant::max_constraint_residual() const { return impl_->max_residual; }

LogRow Plant::Log() const {
  LogRow row;
  row.signals = impl_->truth;
  row.wave_elevation_m = At(impl_->truth, Signal::kWaveElevation);
  row.target_depth_m = At(impl_->truth, Signal::kReferenceDepth);
  return row;
}

double Plant::nominal_winch_speed_gain_mps() const {
  return winch::NominalSpeedGainMps(impl_->sc.winch, impl_->static_tension_N);
}

std::unique_ptr<PlantInterface> MakePlant(const Scenario& scenario) {
  return std::make_unique<Plant>(scenario);
}

}  // namespace hils::sim
