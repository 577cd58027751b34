// Fuzz target: the ST / SCL compiler (plc_emulator/st: parse, check, lower) on one source file,
// with the MB_CLIENT system library the S7 program compiles against. Every input compiles or
// is diagnosed (CompileError, each diagnostic located in the file and rendered); nothing else
// escapes. The root is the first PROGRAM's name, else the only ORGANIZATION_BLOCK.
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz/st_fuzz_util.h"
#include "plc_emulator/runtime/mb_client.h"
#include "plc_emulator/st/engine.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hils::plc::SystemLibrary library = hils::plc::MbClientLibrary();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hils::plc::Compile({{"fuzz.st", text}}, hils::fuzz::FirstProgram(text), &library);
  } catch (const hils::plc::CompileError& e) {
    if (e.diagnostics().empty()) std::abort();  // refused without saying why
    for (const auto& d : e.diagnostics()) {
      if (d.line < 0 || d.col < 0 || d.code.empty()) std::abort();
      d.Render();  // the caret under the span, from the source line
    }
  }
  return 0;
}
