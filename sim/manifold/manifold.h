// Subsea manifold hanging on the rope: a 3-D point mass in water (the pendulum load of Fig. 9).
//
//   (m + f A_i) a_i = F_rope,i - m g delta_iz + f rho g V delta_iz - f 1/2 rho Cd_i A_i |v_i| v_i
// per world axis i = x, y, z (the manifold does not rotate). f in [0, 1] is the submerged
// fraction of the height h (f = 1 below the surface); A_i the added mass per axis.
// Vertical added mass A_z is configured: the paper's 206 t (Eq. 13), or DNV-RP-H103 (2011)
// Sec. 4.6.3 / Table A-2 for a rectangular plate, A_z = rho C_A V_R, V_R = (pi/4) a^2 b
// (a the shorter side), reduced for perforation p by Sec. 4.6.4.3. Quadratic drag DNV-RP-H103
// Sec. 4.6.3.4 / App. B. No waves or current reach 197 m (wave kinematics ~ e^{kz} < 1e-3).
// Integration: symplectic Euler with the drag linearly implicit (stable at any step).
// State: p_WM (3, m, world, z up), v_WM (3, m/s).
#pragma once

#include <Eigen/Core>
#include <string>

#include "config/loader/config_node.h"
#include "sim/environment.h"

namespace hils::sim::manifold {

/// Immutable manifold and water properties (SI).
struct ManifoldParams {
  double mass_kg = 175e3;
  double length_m = 20.3, width_m = 15.0, height_m = 6.1;
  double displaced_volume_m3 = 22.3;       ///< steel volume (175 t / 7,850 kg/m^3), m^3
  double added_mass_z_kg = 206e3;          ///< vertical added mass, kg (paper Eq. 13)
  std::string added_mass_model = "paper";  ///< "paper" (configured value) or "dnv"
  double perforation_pct = 0.0;            ///< dnv variant only
  double added_mass_x_kg = 50e3, added_mass_y_kg = 50e3;
  double drag_coeff_z = 2.5, drag_coeff_x = 2.0, drag_coeff_y = 2.0;
  double area_z_m2 = 304.5, area_x_m2 = 91.5, area_y_m2 = 123.8;  ///< projected areas, m^2
  double water_density_kg_m3 = 1025.0;
  double gravity_mps2 = 9.81;
};

struct ManifoldState {
  Eigen::Vector3d p_WM = Eigen::Vector3d::Zero();  ///< position (rope attachment), world, m
  Eigen::Vector3d v_WM = Eigen::Vector3d::Zero();  ///< velocity, world, m/s
};

struct ManifoldInputs {
  Eigen::Vector3d f_rope_W = Eigen::Vector3d::Zero();  ///< rope force on the manifold, N
};

/// DNV-RP-H103 Table A-2 added-mass coefficient C_A of a rectangular plate, b/a >= 1.
double DnvPlateAddedMassCoefficient(double b_over_a);
/// DNV-RP-H103 heave added mass of a solid/perforated rectangular plate a x b, kg.
double DnvPlateAddedMass(double side1_m, double side2_m, double water_density_kg_m3,
                         double perforation_pct);

/// Submerged fraction f of the height (1 = fully submerged).
double SubmergedFraction(const ManifoldParams& p, double z_m);
/// Submerged weight (m - rho V) g, N (fully submerged).
double SubmergedWeight(const ManifoldParams& p);
/// Undamped heave period on a rope of stiffness k: 2 pi sqrt((m + A_z) / k), s.
double HeaveNaturalPeriod(const ManifoldParams& p, double stiffness_N_per_m);

ManifoldState Step(const ManifoldParams& p, const ManifoldState& s, const ManifoldInputs& in,
                   double dt_s);

/// Loads the `manifold:` section. Keys (all optional, defaults above): mass_t, length_m, width_m,
/// height_m, displaced_volume_m3, added_mass_model (paper|dnv), added_mass_z_t (paper model),
/// perforation_pct (dnv), added_mass_x_t, added_mass_y_t, drag_coeff_x|y|z, area_x|y|z_m2,
/// water_density_kg_m3, gravity_mps2. With `dnv`, added_mass_z_kg is computed here.
ManifoldParams LoadManifoldParams(const config::Node& node, const Environment& env = {});

}  // namespace hils::sim::manifold
