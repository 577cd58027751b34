// Fuzz target: the ST engine (plc_emulator/st) running what the compiler accepts. A program that
// compiles runs a few scans with the clock advancing 10 ms each, between them its variables are
// read, listed and rendered as JSON, and a warm restart follows a STOP. Each scan completes or
// faults (ST1nn, PLC to STOP) within the watchdog's loop budget (lowered to 100,000 here so a
// runaway loop costs milliseconds); it never crashes, throws or hangs (libFuzzer's -timeout).
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz/st_fuzz_util.h"
#include "plc_emulator/runtime/mb_client.h"
#include "plc_emulator/st/engine.h"

namespace {

constexpr int kScans = 4;
constexpr int64_t kCycleNs = 10'000'000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hils::plc::SystemLibrary library = hils::plc::MbClientLibrary();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<const hils::plc::CompiledProgram> program;
  try {
    program = hils::plc::Compile({{"fuzz.st", text}}, hils::fuzz::FirstProgram(text), &library);
  } catch (const hils::plc::CompileError&) {
    return 0;
  }
  hils::plc::ProgramInstance inst(program);
  inst.SetLoopBudget(100'000);
  for (int k = 0; k < kScans; ++k) {
    const bool ok = inst.Scan(k * kCycleNs);
    if (ok == inst.stopped() || ok == inst.fault().has_value()) std::abort();
    if (!ok) {
      inst.fault()->Render();
      inst.Restart();
      if (inst.stopped()) std::abort();
    }
  }
  for (const auto& v : inst.Variables()) {
    if (const auto value = inst.Get(v.name)) inst.Set(v.name, *value);
  }
  inst.ToJson();
  for (const auto& ob : hils::plc::OrganizationBlocks(*program))
    inst.RunBlock(ob, kScans * kCycleNs);
  return 0;
}
