// The plant as the gateway sees it: step with the controller's output, read one signal frame.
// The gateway knows nothing of the physics behind it.
#pragma once

#include <string>

#include "sim/scene.h"
#include "sim/signals.h"

namespace hils::sim {

/// What the outside world feeds the plant each step.
struct PlantCommand {
  double valve_cmd = 0.0;           // fraction [-1, 1], positive = pay out
  bool safe_state = false;          // true: winch to its safe state (valve closed, brake)
  bool brake = false;               // operator's winch brake (uncompensated depth hold)
  double target_depth_m = 0.0;      // logged only; the PLC closes the loop
  double lowering_speed_mps = 0.0;  // logged only
};

/// A steppable plant with a fixed step.
class PlantInterface {
 public:
  virtual ~PlantInterface() = default;
  /// Fixed plant step, s.
  virtual double dt_s() const = 0;
  /// Advances one step with `cmd` held over it.
  virtual void Step(const PlantCommand& cmd) = 0;
  /// Signals of the current state (plant outputs; operator/PLC fields echo the last command).
  virtual SignalFrame Sample() const = 0;
  /// True signals (before any virtual sensor): what the KPIs are taken on. Test doubles
  /// without sensors need not override it.
  virtual SignalFrame Truth() const { return Sample(); }
  /// Operator set-points from the scenario (initial values of target_depth, lowering_speed).
  virtual double initial_target_depth_m() const = 0;
  virtual double initial_lowering_speed_mps() const = 0;
  /// Count of numeric faults seen (plant keeps running, status bit set).
  virtual long warnings() const = 0;
  /// Fixed geometry for a 3-D view; nullptr when the plant has none (test doubles).
  virtual const SceneInfo* scene_info() const { return nullptr; }
  /// Poses of the current step; false when the plant has no scene.
  virtual bool SampleScene(SceneFrame* /*out*/) const { return false; }
};

}  // namespace hils::sim
