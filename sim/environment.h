// The physical constants of a scenario, in one place: read once from its `environment:` section
// by LoadScenario and handed to every model that needs them (sea, hull, crane, manifold), so one
// scenario can never disagree with itself. SI units.
#pragma once

namespace hils::sim {

struct Environment {
  double gravity_mps2 = 9.81;           // g
  double water_density_kg_m3 = 1025.0;  // sea water, rho
};

}  // namespace hils::sim
