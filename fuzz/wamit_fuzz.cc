// Fuzz target: the WAMIT importer (sim/hydro/wamit_reader.cc) on file texts. The input is the
// seven files LoadWamit and LoadWamitRao read, in the order .gdf, .out, .frc, .hst, .1, .3, .4,
// separated by NUL bytes (missing ones are empty). A set of files imports or is refused with a
// std::runtime_error "file:line: message"; the database it gives has one added-mass and damping
// matrix per frequency and one excitation vector per frequency and heading.
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sim/hydro/wamit_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using hils::sim::hydro::WamitText;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  WamitText parts[7] = {{"f.gdf", ""}, {"f.out", ""}, {"f.frc", ""}, {"f.hst", ""},
                        {"f.1", ""},   {"f.3", ""},   {"f.4", ""}};
  for (auto& p : parts) {
    const size_t cut = rest.find('\0');
    p.text = std::string(rest.substr(0, cut));
    rest = cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 1);
  }
  try {
    const hils::sim::hydro::WamitFiles files{parts[0], parts[1], parts[2],
                                             parts[3], parts[4], parts[5]};
    const auto db = hils::sim::hydro::ParseWamit(files);
    if (db.added_mass.size() != db.omega_rad_s.size() ||
        db.damping.size() != db.omega_rad_s.size() ||
        db.excitation.size() != db.heading_rad.size()) {
      std::abort();
    }
    for (const auto& per_heading : db.excitation) {
      if (per_heading.size() != db.omega_rad_s.size()) std::abort();
    }
  } catch (const std::runtime_error&) {
  }
  try {
    hils::sim::hydro::ParseWamitRao(parts[6], 2.0);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
