// Fuzz target: the register-map loader (config/loader/register_map.cc) on YAML text, as
// `hils regmap validate` and the gateway read a map file: parse every entry, the cross-entry
// Validate against sim's signal list, and, for a map without errors, what the gateway builds
// from it (the register image with its owners and mirrors, and the exports: table, CSV,
// Markdown, JSON, TIA). A map is refused with a ConfigError or loads; nothing else escapes.
#include <cstdint>
#include <string>

#include "config/loader/config_node.h"
#include "config/loader/register_map.h"
#include "gateway/register_image.h"
#include "gateway/regmap_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto known = hils::gateway::KnownSignals();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto parsed = hils::config::ParseRegisterMapStringAll(text, "fuzz/map.yaml");
    if (!parsed.errors.empty()) return 0;
    if (!hils::config::Validate(parsed.map, known).empty()) return 0;
    for (const auto& e : parsed.map.entries) hils::config::DecodeBits(e, 5.0);
    hils::gateway::FormatTable(parsed.map);
    hils::gateway::ExportCsv(parsed.map);
    hils::gateway::ExportMarkdown(parsed.map, "fuzz/map.yaml");
    hils::gateway::ExportJson(parsed.map);
    hils::gateway::ExportTia(parsed.map, "fuzz/map.yaml");
    hils::gateway::ExchangeBlocks(parsed.map);
    hils::gateway::RegisterImage image(std::move(parsed.map));
    for (int e = 0; e < static_cast<int>(image.map().entries.size()); ++e) {
      image.SetSi(e, 1.5);
      image.GetSi(e);
    }
  } catch (const hils::config::ConfigError&) {
  }
  return 0;
}
