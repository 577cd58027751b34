// Fuzz target: the scenario loader (sim/scenario.cc and every section reader it calls, on
// config/loader/config_node.cc) on YAML text, rendered back as `hils scenario show --resolved`
// does. The text stands for a file in config/scenarios/, so an overlay's `base: case_1-3.yaml`
// merges onto the shipped case. A scenario loads or is refused with a config::ConfigError
// ("file:line: key: message"); any other exception escaping is a finding.
#include <cstdint>
#include <string>

#include "config/loader/config_node.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hils::sim::ScenarioText rendered;
    const hils::sim::Scenario s = hils::sim::LoadScenarioString(
        text, std::string(HILS_SOURCE_DIR) + "/config/scenarios/fuzz.yaml", &rendered);
    hils::sim::InstrumentMetadata(s);
  } catch (const hils::config::ConfigError&) {
  }
  return 0;
}
