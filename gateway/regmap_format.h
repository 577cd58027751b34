// Views of a register map for commissioning (`hils regmap show|export`): a text table, CSV,
// Markdown (docs/register_map.md is generated with it), the JSON array of docs/architecture.md, and
// a TIA Portal SCL external source for a Siemens S7-1200/1500 MB_CLIENT.
#pragma once

#include <string>

#include "config/loader/register_map.h"

namespace hils::gateway {

/// Aligned text table: table, 0-based address, 1-based Modicon reference, Siemens MB_DATA_ADDR,
/// type, word order, unit, access, range, description.
std::string FormatTable(const config::RegisterMap& map);
std::string ExportCsv(const config::RegisterMap& map);
/// `source` names the map in the generated header (e.g. "config/register_map.yaml").
std::string ExportMarkdown(const config::RegisterMap& map, const std::string& source);
/// The JSON array of docs/architecture.md ("Register map"); memory blocks carry "kind": "memory"
/// and "count".
std::string ExportJson(const config::RegisterMap& map);
/// SCL external source: a non-optimized global DB laid out like the registers (so MB_CLIENT
/// writes straight into it) and an FB that runs the MB_CLIENT requests in sequence.
std::string ExportTia(const config::RegisterMap& map, const std::string& source);

/// Human range text, e.g. "-100 .. 100" ("" for memory blocks, "any" for a type's full range).
std::string RangeText(const config::RegisterEntry& e);

}  // namespace hils::gateway
