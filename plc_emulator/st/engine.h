// IEC 61131-3 Structured Text engine: compile ST sources into an immutable closure tree
// (CompiledProgram) and execute it scan by scan on per-instance variable memory
// (ProgramInstance). Language subset, deviations and diagnostic codes: docs/st_language.md.
#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "plc_emulator/st/system_block.h"

namespace hils::plc {

/// One ST source: `path` is used verbatim in diagnostics.
struct SourceFile {
  std::string path;
  std::string text;
};

/// A compile error or a runtime fault, located in the source (line/col 1-based).
struct Diagnostic {
  std::string file;
  int line = 0;
  int col = 0;
  int length = 1;
  std::string code;      // "ST0nn" compile errors, "ST1nn" runtime faults
  std::string severity;  // "error" or "fault"
  std::string message;
  std::string source_line;
  /// "file:line:col: error[ST012]: message\n<source line>\n<caret under span>\n".
  std::string Render() const;
};

/// Thrown by Compile(); what() is all diagnostics rendered.
class CompileError : public std::exception {
 public:
  explicit CompileError(std::vector<Diagnostic> diagnostics);
  const char* what() const noexcept override { return what_.c_str(); }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
  std::string what_;
};

class CompiledProgram;
namespace st {
struct Type;
}

/// Parses, checks and compiles all files (POUs visible across files, plus the standard FBs);
/// selects PROGRAM or ORGANIZATION_BLOCK `program` (case-insensitive) as the root instance (an
/// empty name selects the only ORGANIZATION_BLOCK of sources without a PROGRAM). Every
/// ORGANIZATION_BLOCK is compiled and laid out (ProgramInstance::RunBlock). With a `library`,
/// its types, then its blocks' interfaces, are compiled with the sources (system_block.h).
/// Throws CompileError.
std::shared_ptr<const CompiledProgram> Compile(const std::vector<SourceFile>& files,
                                               const std::string& program,
                                               const SystemLibrary* library = nullptr);

/// Names (as declared) of every ORGANIZATION_BLOCK of the program, in name order.
std::vector<std::string> OrganizationBlocks(const CompiledProgram& program);

/// Reads a file; throws std::runtime_error on I/O error.
SourceFile ReadSourceFile(const std::string& path);

/// BOOL -> bool; SINT..LINT -> int64_t; USINT..ULINT and BYTE..LWORD -> uint64_t; REAL, LREAL ->
/// double; TIME -> std::string "T#1s500ms" (Set also accepts int64_t milliseconds); enumerations
/// -> std::string enumerator name (Set also accepts the integer value); STRING / WSTRING ->
/// std::string UTF-8 (STRING characters are ISO-8859-1 bytes, WSTRING UTF-16). Set of a string
/// takes UTF-8 text (numbers and BOOL as their decimal text / TRUE / FALSE) and, as an
/// assignment, truncates it to the variable's maximum length; it fails (false, unchanged) for a
/// character a STRING cannot hold (above U+00FF).
using Value = std::variant<bool, int64_t, uint64_t, double, std::string>;

struct VariableInfo {
  std::string name;     // as declared
  std::string type;     // IEC type name, e.g. "REAL", "ARRAY[1..3] OF INT", "TON"
  std::string section;  // VAR, VAR_INPUT, VAR_OUTPUT, VAR_IN_OUT, VAR_TEMP, VAR_GLOBAL, DATA_BLOCK
  bool constant = false;
  bool retain = false;
};

/// Resolved address of an elementary variable: no string lookup per access.
struct VarHandle {
  uint32_t offset = 0;  // byte offset in instance memory
  uint8_t kind = 0;     // internal elementary kind
  /// 0 for a variable. An S7 area location or PLC tag (docs/scl_memory_areas.md): kBitForm | n
  /// is a BOOL, bit n of the byte at `offset`; kBigEndianForm a value stored most significant
  /// byte first (%IW64, %MD100, a REAL tag; a TIME there is S7 TIME, DINT milliseconds).
  uint8_t form = 0;
  static constexpr uint8_t kBitForm = 0x80;
  static constexpr uint8_t kBigEndianForm = 0x40;
};

/// Loop iterations a scan may run before the watchdog faults (ST102, PLC to STOP).
inline constexpr int64_t kDefaultLoopBudget = 10'000'000;

class ProgramInstance {
 public:
  explicit ProgramInstance(std::shared_ptr<const CompiledProgram> program);
  ~ProgramInstance();
  ProgramInstance(const ProgramInstance&) = delete;
  ProgramInstance& operator=(const ProgramInstance&) = delete;

  /// One scan: execute the PROGRAM body once. now_ns is the PLC clock used by TON/TOF/TP.
  /// A runtime fault (div by zero, index out of range, watchdog) sets STOP and returns false;
  /// never throws. Returns false without executing while stopped.
  bool Scan(int64_t now_ns);
  /// Runs ORGANIZATION_BLOCK `ob_name` (case-insensitive) once in this instance's memory, as
  /// Scan runs the root (same STOP/fault semantics). An unknown name faults (ST106, STOP).
  bool RunBlock(std::string_view ob_name, int64_t now_ns);
  /// Services passed to system-block bodies (SystemBlockCall::services()); not owned, may be
  /// null. Attach before the first Scan; must outlive every Scan/RunBlock.
  void AttachServices(SystemServices* services) { services_ = services; }
  SystemServices* services() const { return services_; }
  /// The watchdog's loop budget per scan (kDefaultLoopBudget unless set; fuzz/st_engine_fuzz.cc
  /// lowers it, so a runaway loop costs milliseconds, not seconds).
  void SetLoopBudget(int64_t iterations) { loop_budget_ = iterations; }
  bool stopped() const { return stopped_; }
  const std::optional<Diagnostic>& fault() const { return fault_; }
  /// Warm restart: leave STOP, re-initialise every non-RETAIN variable.
  void Restart();

  /// Case-insensitive path of a PROGRAM-level (or global) variable or a member:
  /// "sp", "pid.lmn", "arr[2]", "m[1,2].x"; an S7 address "%I0.0", "%IW64", "%MD100" (BOOL, BYTE,
  /// WORD, DWORD in S7 byte order); a PLC tag "Start_Button" or "\"Start_Button\""; any of
  /// these followed by slices ".%X3", ".%B0", ".%W1", ".%D0".
  std::optional<Value> Get(std::string_view path) const;
  /// Converts to the variable's type (integers wrap, reals round); false if unknown path,
  /// non-elementary target or an unconvertible value.
  bool Set(std::string_view path, const Value& v);
  /// Top-level variables (program and globals) with their IEC type name and section; PLC tags
  /// with section "PLC_TAG" (the areas %I/%Q/%M themselves are not listed).
  std::vector<VariableInfo> Variables() const;
  /// Program variables (and globals) as one JSON object; FB instances and structs nested,
  /// arrays as lists, BOOL true/false, TIME and enums as strings; then the PLC tags by name.
  std::string ToJson() const;

  /// Fast path for the runtime: resolve once, then access without string lookups.
  std::optional<VarHandle> Resolve(std::string_view path) const;
  // A handle of an S7 area location costs one predictable branch (VarHandle::form) more.
  double GetReal(VarHandle h) const;    // any elementary kind as double; TIME in ms
  void SetReal(VarHandle h, double v);  // converted like LREAL_TO_<type>; TIME in ms
  bool GetBool(VarHandle h) const;      // nonzero -> true
  void SetBool(VarHandle h, bool v);
  int64_t GetInt(VarHandle h) const;    // integers, TIME in ns, reals truncated
  void SetInt(VarHandle h, int64_t v);  // wraps to the type's width; TIME in ns

  const CompiledProgram& program() const { return *program_; }

 private:
  bool Execute(const st::Type* block, uint32_t off, int64_t initial_call_off, int64_t now_ns);

  std::shared_ptr<const CompiledProgram> program_;
  SystemServices* services_ = nullptr;
  std::vector<uint64_t> memory_;  // 8-byte aligned variable memory
  bool stopped_ = false;
  std::optional<Diagnostic> fault_;
  int64_t loop_budget_ = kDefaultLoopBudget;
};

}  // namespace hils::plc
