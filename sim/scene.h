// What a 3-D view needs to draw the plant: fixed geometry once (SceneInfo), poses per step
// (SceneFrame). World frame as in the plant: x forward (bow at rest), y port, z up, origin at
// the vessel reference point O in the still-water plane. SI units, radians.
#pragma once

#include <array>
#include <vector>

#include "sim/waves/sea.h"

namespace hils::sim {

/// Fixed geometry of a scenario.
struct SceneInfo {
  // Hull as a box in the vessel frame (origin O midship at the waterline, z up).
  double hull_length_m = 0.0, hull_beam_m = 0.0, hull_depth_m = 0.0, hull_draft_m = 0.0;
  // Crane joint set-up (locked arms): slew from +x ccw, arm angles from horizontal.
  double crane_slew_rad = 0.0, lower_arm_rad = 0.0, upper_arm_rad = 0.0;
  double pedestal_radius_m = 0.0;
  // Manifold box (length along x, width along y, height), m.
  double manifold_length_m = 0.0, manifold_width_m = 0.0, manifold_height_m = 0.0;
  // The plant's own sea: zeta(x, y, t) = r(t) sum a cos(w t - k (x cos b + y sin b) + phi).
  waves::Sea sea;
};

/// Poses of one plant step, world frame.
struct SceneFrame {
  double t_s = 0.0;
  std::array<double, 6> vessel_pose{};  ///< x, y, z of O (m); roll, pitch, yaw (rad)
  /// Crane points: pedestal base, pedestal top (slew bearing), boom foot, knuckle, tip.
  std::array<std::array<double, 3>, 5> crane_points{};
  /// Manifold reference point: the rope attachment at the top of the body (its depth is
  /// manifold_depth); the body extends manifold_height_m below it. m, z up.
  std::array<double, 3> manifold{};
};

}  // namespace hils::sim
