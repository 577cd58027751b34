// Fuzz target: the ST / SCL compiler (plc_emulator/st: parse, check, lower) on one source file,
// with the MB_CLIENT system library the S7 program compiles against. Every input compiles or
// is diagnosed (CompileError, each diagnostic located in the file and rendered); nothing else
// escapes. The root is the first PROGRAM's name, else the only ORGANIZATION_BLOCK.
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "plc_emulator/runtime/mb_client.h"
#include "plc_emulator/st/engine.h"

namespace {

// The identifier after the first "PROGRAM" keyword (any case), or "".
std::string FirstProgram(const std::string& text) {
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hils::plc::SystemLibrary library = hils::plc::MbClientLibrary();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hils::plc::Compile({{"fuzz.st", text}}, FirstProgram(text), &library);
  } catch (const hils::plc::CompileError& e) {
    if (e.diagnostics().empty()) std::abort();  // refused without saying why
    for (const auto& d : e.diagnostics()) {
      if (d.line < 0 || d.col < 0 || d.code.empty()) std::abort();
      d.Render();  // the caret under the span, from the source line
    }
  }
  return 0;
}
