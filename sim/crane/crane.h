// The OSV and its knuckle-boom crane as a natural-coordinate multibody (paper Fig. 9, Eq. 9):
//   body 0 barge (free, hydro forces), 1 pedestal (welded to the deck),
//   2 lower arm (revolute at the boom foot + angle lock), 3 upper arm (revolute at the knuckle +
//   angle lock). The rope pulls on the upper-arm tip T.
// Vessel frame (body 0): origin O at midship, centreline, still waterline; x fwd, y port, z up.
// Barge coupling (team contract): xi = H (q_0 - q_0^ref) with the constant 6 x 12 map
//   xi = [r_x, r_y, r_z, (v_z - w_y)/2, (w_x - u_z)/2, (u_y - v_x)/2]  (small rotations),
// generalised force Q_0 += H^T F_hydro, added mass M_0 += H^T A_inf H; gravity m g at every
// body's CoG; static buoyancy rho g V as a vertical world force at body-fixed B.
// State: multibody::MultibodyState (4 bodies x 12 coordinates, 42 constraint rows).
#pragma once

#include <Eigen/Dense>

#include "config/loader/config_node.h"
#include "sim/environment.h"
#include "sim/multibody/multibody.h"

namespace hils::sim::crane {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One boom arm: a slender box beam from its root joint to its tip.
struct ArmParams {
  double length_m = 0.0;
  double mass_kg = 0.0;
  double elevation_rad = 0.0;  ///< locked angle above the deck plane (negative = pointing down)
  double cog_fraction = 0.45;  ///< CoG position from the root, fraction of length
  double section_width_m = 1.5, section_height_m = 2.0;
};

/// Immutable crane geometry and solver settings (vessel frame, SI). Defaults: a ~250 t offshore
/// knuckle-boom crane on the paper's 85 m OSV (docs/mechanics.md).
struct CraneParams {
  Vector3d p_OP = Vector3d(-10.0, -6.5, 1.4);  ///< pedestal base on deck (aft, starboard), m
  double slew_rad = -1.5707963267948966;       ///< boom direction from +x, ccw (-90 = starboard)
  double pedestal_height_m = 12.0;
  double pedestal_mass_kg = 60e3;  ///< pedestal, slewing ring, house and winch
  double pedestal_radius_m = 2.5;
  double boom_foot_offset_m = 1.5;  ///< boom foot from the slew axis, along the boom direction
  ArmParams lower{22.0, 70e3, 1.3089969389957472, 0.45, 1.8, 2.2};   ///< main boom, 75 deg
  ArmParams upper{16.0, 40e3, -0.8726646259971648, 0.45, 1.4, 1.8};  ///< knuckle jib, -50 deg
  double del_step_s = 0.005;  ///< multibody (DEL) step; rope/manifold/winch run at plant dt
  double constraint_tolerance = 1e-10;  ///< max |Phi| per DEL step, m or 1
  double gravity_mps2 = 9.81;
};

/// Barge (hull) mass properties and hydrostatic data (vessel frame).
struct BargeParams {
  double mass_kg = 0.0;
  Vector3d p_OG = Vector3d::Zero();   ///< hull CoG, m
  Matrix3d I_G = Matrix3d::Zero();    ///< hull inertia about its CoG, kg m^2
  Matrix6d a_inf = Matrix6d::Zero();  ///< infinite-frequency added mass about O
  double buoyancy_N = 0.0;            ///< rho g V at design draft
  Vector3d p_OB = Vector3d::Zero();   ///< centre of buoyancy, m
};

/// The assembled multibody model (immutable).
struct CraneModel {
  CraneParams crane;
  BargeParams barge;
  multibody::MultibodyParams mb;
  Eigen::VectorXd q0;              ///< assembled coordinates (xi = 0)
  Eigen::Matrix<double, 6, 12> H;  ///< xi = H (q_barge - q0_barge)
  int barge_body = 0, pedestal_body = 1, lower_body = 2, upper_body = 3;  ///< body indices
  Vector3d p_tip_upper = Vector3d::Zero();  ///< tip in the upper-arm body frame
  Vector3d p_OT = Vector3d::Zero();         ///< tip in the vessel frame at assembly
};

struct CraneState {
  multibody::MultibodyState mb;
};

struct CraneInputs {
  Vector6d f_hydro = Vector6d::Zero();  ///< hydro force/moment about O (world axes), N, N m
  Vector3d f_tip_W = Vector3d::Zero();  ///< rope force on the tip, world, N
};

/// Tip position in the vessel frame from the locked angles (closed-form forward kinematics).
Vector3d TipInVesselFrame(const CraneParams& p);
/// Total crane mass (pedestal + arms), kg.
double CraneMass(const CraneParams& p);
/// Rigid-body mass matrix of the crane parts about O (vessel axes, Fossen 2011 eq. 3.44 form),
/// for a frequency-domain model consistent with this multibody.
Matrix6d CraneRigidBodyMass(const CraneParams& p);

/// Ship (hull + crane) loading for BalancedBarge.
struct ShipLoading {
  double displacement_kg = 0.0;      ///< rho V
  Vector3d p_OB = Vector3d::Zero();  ///< centre of buoyancy
  double z_G_m = 0.0;                ///< vertical CoG of hull + crane (vessel frame, z up)
  Vector3d radii_of_gyration_m = Vector3d::Zero();  ///< hull + crane about their CoG
  double static_tip_load_N = 0.0;  ///< rope tension at rest (the hanging load's weight)
  double gravity_mps2 = 9.81;
  Matrix6d a_inf = Matrix6d::Zero();
};
/// Hull mass properties so hull + crane + hanging load float level at xi = 0:
/// m_hull = rho V - m_crane - T/g, hull CoG x, y such that all weights sit above B, hull z_G
/// and inertia such that hull + crane have z_G_m and the given radii of gyration.
BargeParams BalancedBarge(const CraneParams& crane, const ShipLoading& ship);

/// Assembles the multibody at xi = 0.
CraneModel BuildCrane(const CraneParams& crane, const BargeParams& barge);
/// At rest at xi = 0.
CraneState InitialCraneState(const CraneModel& m);
/// At rest with the whole (locked) assembly rigidly displaced by xi (rotation vector xi[3..5]
/// about O, then translation xi[0..2]); constraints hold exactly.
CraneState DisplacedCraneState(const CraneModel& m, const Vector6d& xi);

/// Generalised force at the state's q: gravity, buoyancy at B, H^T f_hydro, rope at the tip.
Eigen::VectorXd GeneralisedForce(const CraneModel& m, const CraneState& s, const CraneInputs& in);
/// The same into *Q (resized to n; no allocation once sized).
void GeneralisedForce(const CraneModel& m, const CraneState& s, const CraneInputs& in,
                      Eigen::VectorXd* Q);
/// One DEL step of m.crane.del_step_s.
CraneState Step(const CraneModel& m, const CraneState& s, const CraneInputs& in);

/// Scratch of a step in place (no physics).
struct CraneStepWork {
  Eigen::VectorXd Q;
  multibody::StepWork mb;
};
/// The same step in place, equal to Step's to the bit.
void StepInPlace(const CraneModel& m, CraneState* s, const CraneInputs& in, CraneStepWork* work);

/// Vessel generalised displacement xi (6) and velocity.
Vector6d Xi(const CraneModel& m, const CraneState& s);
Vector6d XiDot(const CraneModel& m, const CraneState& s);
/// Crane tip position and velocity in the world frame.
Vector3d TipPosition(const CraneModel& m, const CraneState& s);
Vector3d TipVelocity(const CraneModel& m, const CraneState& s);

/// Loads the `crane:` section. Keys (optional, defaults above): pedestal_base_m [x, y, z],
/// slew_deg, pedestal_height_m, pedestal_mass_t, pedestal_radius_m, boom_foot_offset_m,
/// lower_arm / upper_arm {length_m, mass_t, elevation_deg, cog_fraction, section_width_m,
/// section_height_m}, del_step_s, constraint_tolerance, gravity_mps2.
CraneParams LoadCraneParams(const config::Node& node, const Environment& env = {});

}  // namespace hils::sim::crane
