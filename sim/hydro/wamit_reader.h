// Importer for WAMIT v6/v7 numeric output (WAMIT User Manual, ch. 4 "Output files"):
//   .1   PER I J Abar [Bbar]      A = Abar rho L^k, B = Bbar rho w L^k,
//                                 k = 3 (i,j <= 3), 4 (mixed), 5 (i,j >= 4)
//        PER = -1 -> w = 0 (A only), PER = 0 -> w = infinity (A only)
//   .3   PER BETA I Mod Pha Re Im X = Xbar rho g a L^m, m = 2 (i <= 3), 3 (i >= 4)
//   .hst I J Cbar                 C = Cbar rho g L^k, k = 2 (33), 3 (34, 35), 4 (rotations)
//   .4   PER BETA I Mod Pha Re Im xi = xibar a / L^n, n = 0 (translations), 1 (rotations)
// Phases are of Re{q e^{i w t}}, in degrees. ULEN and g come from the .gdf header (line 2),
// volume and centre of buoyancy from the .out log, mass properties from the .frc (alternative
// form 1: VCG and radii of gyration XPRDCT about the body origin; mass = rho V, x_G = x_B).
// The .hst holds the full restoring (waterplane + rho g V z_B - m g z_G); the importer removes
// the buoyancy/gravity terms to give c_waterplane. A y-symmetric body (ISY = 1 in the .gdf) with
// headings in [0, 180] deg is mirrored to (180, 360): X_i(-beta) = s_i X_i(beta), s = +-+-+-.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/hydro/hydro_database.h"

namespace hils::sim::hydro {

/// Loads `base`.1, .3, .hst, .frc, .gdf and .out (e.g. base = ".../fpso/fpso"). Throws
/// std::runtime_error "file:line: message" on a missing file or malformed line.
HydroDatabase LoadWamit(const std::string& base, double water_density_kg_m3 = 1025.0);

/// One WAMIT output file's text and the name its errors give.
struct WamitText {
  std::string name;
  std::string text;
};
/// The files LoadWamit reads (f1: the .1 file, f3: the .3 file).
struct WamitFiles {
  WamitText gdf, out, frc, hst, f1, f3;
};
/// LoadWamit on texts already read (LoadWamit reads the six files, then calls this).
HydroDatabase ParseWamit(const WamitFiles& files, double water_density_kg_m3 = 1025.0);

/// One WAMIT .4 (or .3) record set, dimensional: rao[{period_s, heading_deg}] = 6 complex.
struct WamitRaoTable {
  std::map<std::pair<double, double>, Vector6cd> values;
};
/// Reads a .4 motion RAO file (scale = ULEN for the rotations: xi = xibar / L^n).
WamitRaoTable LoadWamitRao(const std::string& path, double ulen_m = 1.0);
/// LoadWamitRao on a text already read.
WamitRaoTable ParseWamitRao(const WamitText& file, double ulen_m = 1.0);

}  // namespace hils::sim::hydro
