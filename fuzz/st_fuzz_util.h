// Shared by the two ST fuzz targets (st_compile_fuzz.cc, st_engine_fuzz.cc).
#pragma once

#include <cctype>
#include <string>

namespace hils::fuzz {

// The identifier after the first "PROGRAM" keyword (any case), or "" (then the only OB
// is the entry).
inline std::string FirstProgram(const std::string& text) {
  std::string upper(text);
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (size_t at = upper.find("PROGRAM"); at != std::string::npos;
       at = upper.find("PROGRAM", at + 1)) {
    if (at > 0 && (std::isalnum(static_cast<unsigned char>(upper[at - 1])) || upper[at - 1] == '_'))
      continue;
    size_t i = at + 7, j;
    if (i >= text.size() || !std::isspace(static_cast<unsigned char>(text[i]))) continue;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    for (j = i;
         j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_');
         ++j) {
    }
    if (j > i) return text.substr(i, j - i);
  }
  return "";
}

}  // namespace hils::fuzz
