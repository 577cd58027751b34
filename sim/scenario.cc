#include "sim/scenario.h"

#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>

#include <fmt/format.h>

namespace hils::sim {

namespace {

// Every entry point: `root` is the scenario's mapping (its `base:` chain merged), `path` its file.
Scenario LoadScenarioFrom(const config::Node& root, const std::string& path, ScenarioText* text) {
  Scenario s;
  s.file = path;
  s.name = root.String("name", std::filesystem::path(path).stem().string());
  if (root.Has("name") && root.FileOf("name") != root.file()) {
    // The name picks the results folder: an overlay that inherited it would overwrite its base's.
    throw config::ConfigError(
        fmt::format("{}:{}: name: \"{}\" is inherited from {}; an overlay states its own name",
                    root.file(), root.line(), s.name, root.FileOf("name")));
  }
  s.description = root.String("description", "");
  s.seed = static_cast<uint64_t>(root.Integer("seed", 0, 4294967295LL));
  s.step_s = root.Number("step_s", 1e-5, 0.1);
  s.duration_s = root.Number("duration_s", 0.0, 1e6);
  s.log_interval_s = root.Number("log_interval_s", s.step_s, 10.0, 0.01);
  if (const auto ev = root.OptionalChild("evaluation")) {
    s.evaluation_start_s = ev->Number("start_s", 0.0, 1e6);
    ev->Finish();
  }
  // Physical constants: one section, read once, handed to every model (sim/environment.h).
  const config::Node env = root.Child("environment");
  s.environment.gravity_mps2 = env.Number("gravity_mps2", 9.7, 9.9);
  s.environment.water_density_kg_m3 = env.Number("water_density_kg_m3", 990.0, 1050.0);
  env.Finish();
  // The per-model copies these keys used to be.
  const std::pair<const char*, const char*> moved[] = {{"sea", "gravity_m_s2"},
                                                       {"vessel", "rho_kg_m3"},
                                                       {"crane", "gravity_mps2"},
                                                       {"manifold", "gravity_mps2"},
                                                       {"manifold", "water_density_kg_m3"}};
  for (const auto& [section, key] : moved) {
    const auto n = root.OptionalChild(section);
    if (!n || !n->Has(key)) continue;
    const bool g = std::string_view(key).find("gravity") != std::string_view::npos;
    n->Fail(key, fmt::format("moved to environment.{}: one value for every model",
                             g ? "gravity_mps2" : "water_density_kg_m3"));
  }
  s.sea = waves::LoadSeaParams(root.Child("sea"), s.environment);
  s.vessel = hydro::LoadVesselConfig(root.Child("vessel"), s.environment);
  s.crane = crane::LoadCraneParams(root.Child("crane"), s.environment);
  s.rope = rope::LoadRopeParams(root.Child("rope"));
  s.manifold = manifold::LoadManifoldParams(root.Child("manifold"), s.environment);
  s.winch = winch::LoadWinchParams(root.Child("winch"));
  if (s.vessel.source == hydro::VesselConfig::Source::kBuiltinOsv) {
    // The pedestal stands on the deck: inside the hull's length and beam.
    const auto& o = s.vessel.osv;
    const Eigen::Vector3d& b = s.crane.p_OP;
    if (std::abs(b.x()) > 0.5 * o.length_m || std::abs(b.y()) > 0.5 * o.beam_m) {
      root.Child("crane").Fail(
          "pedestal_base_m",
          fmt::format("({}, {}) m is off the {} x {} m hull (|x| <= L/2, |y| <= B/2)", b.x(), b.y(),
                      o.length_m, o.beam_m));
    }
  }
  s.sensors = LoadSensorParams(root.Section("sensors"), s.seed, s.step_s);  // f_s <= 1 / step_s
  const config::Node op = root.Child("operation");
  s.operation.target_depth_m = op.Number("target_depth_m", 0.0, 3000.0);
  s.operation.lowering_speed_mps = op.Number("lowering_speed_mps", -2.0, 2.0, 0.0);
  op.Finish();
  s.controller = control::LoadAhcControllerParams(root.Child("controller"));
  s.faults = LoadFaults(root);
  if (s.evaluation_start_s >= s.duration_s && s.duration_s > 0) {
    root.Fail("evaluation",
              fmt::format("start_s ({:g} s) must be before duration_s ({:g} s, {})",
                          s.evaluation_start_s, s.duration_s, root.FileOf("duration_s")));
  }
  root.Finish();
  s.code_defaults = root.fallbacks();
  if (text) {
    text->files = root.files();
    text->merged = root.MergedYaml();
    text->resolved = root.ResolvedYaml();
  }
  return s;
}

}  // namespace

Scenario LoadScenario(const std::string& path, ScenarioText* text) {
  return LoadScenarioFrom(config::Node::LoadFile(path), path, text);
}

Scenario LoadScenario(const config::Node& root, const std::string& path, ScenarioText* text) {
  return LoadScenarioFrom(root, path, text);
}

Scenario LoadScenarioString(const std::string& yaml, const std::string& name, ScenarioText* text) {
  return LoadScenarioFrom(config::Node::LoadString(yaml, name), name, text);
}

std::map<std::string, std::string> InstrumentMetadata(const Scenario& sc) {
  int modelled = 0;
  for (const SensorChannelParams& c : sc.sensors.channel) {
    modelled += c.noise_std > 0 || c.quantum > 0 || c.latency_s > 0 || c.sample_rate_hz > 0 ||
                c.bandwidth_hz > 0 || c.bias != 0 || c.bias_drift_per_sqrt_s > 0 ||
                c.dropout_rate_per_s > 0;
  }
  return {{"instruments", modelled ? fmt::format("modelled on {} channels", modelled) : "ideal"},
          {"depth_source", sc.controller.law.depth_source == 1 ? "estimated" : "measured"}};
}

}  // namespace hils::sim
