// Execution model of the ST engine (internal): types with byte layouts, the closure tree
// (ExprNode / StmtNode) and the immutable CompiledProgram. See docs/st_language.md "VM design".
//
// Memory: one 8-byte-aligned byte array per ProgramInstance holding, in order, the VAR_GLOBALs,
// every FUNCTION's static frame (IEC forbids recursion, so one frame per function suffices),
// per-call-site argument scratch, and the root PROGRAM instance. FB instances are laid out inline
// in their parent. Code addresses variables relative to Ctx::self (the running FB/PROGRAM
// instance), Ctx::mem (globals, function frames) or Ctx::fbp (the FB instance being called).
#pragma once

#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "plc_emulator/st/ast.h"
#include "plc_emulator/st/engine.h"
#include "plc_emulator/st/s7_address.h"
#include "plc_emulator/st/system_block.h"

namespace hils::plc::st {

enum class TK : uint8_t {
  kBool,
  kSInt,
  kInt,
  kDInt,
  kLInt,
  kUSInt,
  kUInt,
  kUDInt,
  kULInt,
  kByte,
  kWord,
  kDWord,
  kLWord,
  kReal,
  kLReal,
  kTime,
  kTod,   // TIME_OF_DAY: UDINT ms since midnight (S7)
  kDate,  // DATE: UINT days since 1990-01-01 (S7)
  kEnum,
  kArray,
  kStruct,
  kFb,
  kVariant,  // VAR_IN_OUT of type VARIANT: a 16-byte slot {address, const VariantActual*}
  kString,   // S7 STRING[n]: max length byte, current length byte, n characters (bytes)
  kWString   // S7 WSTRING[n]: max length, current length (16-bit each), n 16-bit characters
};

inline bool IsSignedInt(TK k) { return k >= TK::kSInt && k <= TK::kLInt; }
inline bool IsUnsignedInt(TK k) { return k >= TK::kUSInt && k <= TK::kULInt; }
inline bool IsInt(TK k) { return k >= TK::kSInt && k <= TK::kULInt; }
inline bool IsBits(TK k) { return k >= TK::kByte && k <= TK::kLWord; }
inline bool IsReal(TK k) { return k == TK::kReal || k == TK::kLReal; }
inline bool IsElementary(TK k) { return k <= TK::kEnum; }
/// STRING / WSTRING: not elementary (no scalar node kind); see string_nodes.h.
inline bool IsString(TK k) { return k == TK::kString || k == TK::kWString; }
inline bool IsIntLike(TK k) { return IsInt(k) || IsBits(k); }
inline bool IsDateTime(TK k) { return k == TK::kTod || k == TK::kDate; }
/// 64-bit unsigned kinds need unsigned compare/divide on the int64 bit pattern.
inline bool IsU64(TK k) { return k == TK::kULInt || k == TK::kLWord; }
int BitWidth(TK k);

struct Type;

struct Member {
  std::string name;  // upper-cased
  std::string text;  // as declared
  const Type* type = nullptr;
  uint32_t offset = 0;
  Section section = Section::kVar;
  bool constant = false;
  bool retain = false;
  bool hidden = false;  // "__" internals of the standard FBs: not printed
  bool db = false;      // a DATA_BLOCK (global)
  Loc loc;
};

struct FbCode;
struct SystemBlockType;

struct Type {
  TK kind = TK::kBool;
  std::string name;  // IEC name as printed ("INT", "ARRAY[1..3] OF INT", "TON")
  uint32_t size = 0;
  uint32_t align = 1;
  // kArray
  const Type* elem = nullptr;
  std::vector<std::pair<int64_t, int64_t>> dims;
  std::vector<uint32_t> strides;  // bytes per index step, per dimension
  // kStruct / kFb (FB: every variable, in layout order)
  std::vector<Member> members;
  // kEnum
  std::vector<std::pair<std::string, int64_t>> enumerators;
  // Initial image of one value of this type (size bytes).
  std::vector<uint8_t> defaults;
  // kFb: body (PROGRAM and FUNCTION_BLOCK)
  FbCode* code = nullptr;
  bool is_program = false;  // PROGRAM or ORGANIZATION_BLOCK: not callable, not a type
  const SystemBlockType* system = nullptr;  // kFb of a system block: C++ body
  bool in_progress = false;
  bool done = false;

  const Member* Find(const std::string& upper) const {
    for (const Member& m : members) {
      if (m.name == upper) return &m;
    }
    return nullptr;
  }
};

/// Runtime fault thrown inside the closure tree, caught by ProgramInstance::Scan.
struct Fault {
  const char* code;
  std::string message;
  uint32_t loc;
};

struct Ctx {
  uint8_t* mem = nullptr;
  uint8_t* self = nullptr;
  uint8_t* fbp = nullptr;
  int64_t now_ns = 0;
  int64_t budget = 0;                  // loop iterations left in this scan (watchdog)
  int64_t budget_limit = 0;            // the scan's budget, for the watchdog's message
  SystemServices* services = nullptr;  // passed to system-block bodies
};

template <class T>
inline T Ld(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <class T>
inline void St(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

struct StmtNode;
using StmtUP = std::unique_ptr<StmtNode>;

struct ExprNode {
  virtual ~ExprNode() = default;
  /// Superinstruction hook: a statement storing this node's value at base+off in one step
  /// (target storage type == evaluation type), or null. May move the node's operands out.
  virtual StmtUP FuseStore(int base, uint32_t off);
  /// Hook of a REAL `a o1 b` node with leaf operands: `x := (a o1 b) o2 c` as one statement
  /// storing at self + off (c: the variable at self + c_off, or the constant c_val), or null.
  virtual StmtUP FuseStore3(int o2, bool c_const, uint32_t c_off, float c_val, uint32_t off);
  /// Superinstruction hook of BOOL nodes: `IF self THEN t ELSE e END_IF` as one statement that
  /// evaluates this node's type statically (no virtual call for the condition), or null. On
  /// success takes ownership of *self (== this) and the blocks.
  virtual StmtUP FuseIf(std::unique_ptr<ExprNode>& self, std::vector<StmtUP>& t,
                        std::vector<StmtUP>& e);
  virtual bool B(Ctx&) const { __builtin_trap(); }
  virtual int64_t I(Ctx&) const { __builtin_trap(); }
  virtual float F(Ctx&) const { __builtin_trap(); }
  virtual double D(Ctx&) const { __builtin_trap(); }
  uint32_t loc = 0;
};
using ExprUP = std::unique_ptr<ExprNode>;

template <class V>
inline V Ev(const ExprNode& n, Ctx& c);
template <>
inline bool Ev<bool>(const ExprNode& n, Ctx& c) {
  return n.B(c);
}
template <>
inline int64_t Ev<int64_t>(const ExprNode& n, Ctx& c) {
  return n.I(c);
}
template <>
inline float Ev<float>(const ExprNode& n, Ctx& c) {
  return n.F(c);
}
template <>
inline double Ev<double>(const ExprNode& n, Ctx& c) {
  return n.D(c);
}

/// CRTP: a node producing V implements `V Eval(Ctx&) const`.
template <class V, class Derived>
struct ExprOf;
template <class Derived>
struct ExprOf<bool, Derived> : ExprNode {
  bool B(Ctx& c) const final { return static_cast<const Derived*>(this)->Eval(c); }
  StmtUP FuseIf(std::unique_ptr<ExprNode>& self, std::vector<StmtUP>& t,
                std::vector<StmtUP>& e) override;  // defined in nodes.h (IfT)
};
template <class Derived>
struct ExprOf<int64_t, Derived> : ExprNode {
  int64_t I(Ctx& c) const final { return static_cast<const Derived*>(this)->Eval(c); }
};
template <class Derived>
struct ExprOf<float, Derived> : ExprNode {
  float F(Ctx& c) const final { return static_cast<const Derived*>(this)->Eval(c); }
};
template <class Derived>
struct ExprOf<double, Derived> : ExprNode {
  double D(Ctx& c) const final { return static_cast<const Derived*>(this)->Eval(c); }
};

struct AddrNode {
  virtual ~AddrNode() = default;
  virtual uint8_t* Addr(Ctx& c) const = 0;
};
using AddrUP = std::unique_ptr<AddrNode>;

enum class Flow : uint8_t { kNext, kExit, kContinue, kReturn };

struct StmtNode {
  StmtNode() : next(End()) {}
  virtual ~StmtNode() = default;
  virtual Flow Exec(Ctx& c) const = 0;
  /// True if Exec may return anything but Flow::kNext (EXIT/CONTINUE/RETURN inside).
  virtual bool MayJump() const { return false; }
  /// True if Exec ends with `return Continue(c)`: a block of such nodes runs as a chain, each
  /// node tail-calling the next (one indirect jump per statement, no loop in the parent).
  virtual bool Chains() const { return false; }
  Flow Continue(Ctx& c) const { return next->Exec(c); }
  /// Links this node to the statement after it (a fused IF also links its branches' ends).
  virtual void SetNext(const StmtNode* n) { next = n; }
  /// The statement after this one in a chained block (set by Chain() only; a chained block
  /// runs via RunChain), else End(): never null, so Continue needs no test.
  const StmtNode* next;
  uint32_t loc = 0;
  /// Immutable shared end-of-chain node: Exec returns Flow::kNext.
  static const StmtNode* End();

 protected:
  struct EndTag {};
  explicit StmtNode(EndTag) : next(nullptr) {}
};
struct EndNode final : StmtNode {
  EndNode() : StmtNode(EndTag{}) {}
  Flow Exec(Ctx&) const override { return Flow::kNext; }
};
inline const StmtNode* StmtNode::End() {
  static const EndNode end;
  return &end;
}
using Block = std::vector<StmtUP>;

inline bool MayJump(const Block& b) {
  for (const StmtUP& s : b) {
    if (s->MayJump()) return true;
  }
  return false;
}
/// A block without EXIT/CONTINUE/RETURN: no flow test per statement.
inline void RunStraight(const Block& b, Ctx& c) {
  for (const StmtUP& s : b) s->Exec(c);
}
/// Links a block whose nodes all chain and cannot jump; false (block untouched) otherwise.
/// Its owner must then run it with RunChain only.
inline bool Chain(Block& b) {
  for (const StmtUP& s : b) {
    if (!s->Chains() || s->MayJump()) return false;
  }
  for (size_t i = 0; i + 1 < b.size(); ++i) b[i]->SetNext(b[i + 1].get());
  return true;
}
inline void RunChain(const Block& b, Ctx& c) {
  if (!b.empty()) b.front()->Exec(c);
}

inline StmtUP ExprNode::FuseStore(int, uint32_t) { return nullptr; }
inline StmtUP ExprNode::FuseStore3(int, bool, uint32_t, float, uint32_t) { return nullptr; }
inline StmtUP ExprNode::FuseIf(std::unique_ptr<ExprNode>&, std::vector<StmtUP>&,
                               std::vector<StmtUP>&) {
  return nullptr;
}

inline Flow RunBlock(const Block& b, Ctx& c) {
  for (const StmtUP& s : b) {
    Flow f = s->Exec(c);
    if (f != Flow::kNext) return f;
  }
  return Flow::kNext;
}

/// Body of a PROGRAM or FUNCTION_BLOCK type, shared by all its instances.
struct FbCode {
  const Type* type = nullptr;
  Block body;
  std::vector<std::pair<uint32_t, uint32_t>> temps;  // (offset, size) re-initialised per call
  void Run(Ctx& c) const {
    for (const auto& [off, size] : temps)
      std::memcpy(c.self + off, type->defaults.data() + off, size);
    if (chained) {
      RunChain(body, c);
    } else if (straight) {
      RunStraight(body, c);
    } else {
      RunBlock(body, c);
    }
  }
  // Set by the compiler once the body is built: no RETURN / linked by Chain().
  bool straight = false;
  bool chained = false;
};

/// A FUNCTION: static frame in global memory, re-initialised per call.
struct FuncCode {
  std::string name, text;
  const Pou* pou = nullptr;
  Type* frame = nullptr;      // kStruct describing the frame layout
  uint32_t frame_off = 0;     // absolute
  uint32_t inputs_size = 0;   // VAR_INPUT + VAR_IN_OUT pointers come first
  const Type* ret = nullptr;  // null for VOID
  uint32_t ret_off = 0;       // absolute
  Block body;
  bool compiled = false;
  std::vector<FuncCode*> callees;
};

struct GlobalVar {
  Member m;  // offset absolute
};

/// A PLC tag of a tag table (.csv source): a global name for an S7 area location.
struct PlcTag {
  std::string name;     // upper-cased
  std::string text;     // as in the table
  std::string table;    // the Path column (tag table name)
  std::string comment;  // the Comment column
  const Type* type = nullptr;
  S7Address addr;
  uint32_t offset = 0;  // absolute offset of the address's first byte
  Loc loc;              // the row in the CSV (col 0)
};

/// One system-block type (SystemLibrary::blocks): its definition and the member lookup its
/// calls use (built once at compile time; a call compares no strings beyond this map).
struct SystemBlockType {
  SystemBlockDef def;
  const Type* type = nullptr;
  std::map<std::string, const Member*, std::less<>> members;  // upper-case name
};

/// An elementary leaf of a VARIANT actual, in declaration order (DataArea's words and bits).
struct VariantLeaf {
  uint32_t off;  // from the actual's address
  TK kind;
  uint32_t word;      // first register of this leaf (0 when the area has no register form)
  uint32_t size = 0;  // STRING/WSTRING leaves: bytes of the S7 image (header + characters)
};

/// The actual bound to a VARIANT at one call site (compile-time part; the address is bound at
/// run time into the slot).
struct VariantActual {
  const Type* type = nullptr;
  std::string path;
  std::vector<VariantLeaf> leaves;
  size_t word_count = 0;
  size_t bit_count = 0;
};

/// An ORGANIZATION_BLOCK's instance in the program memory.
struct ObInstance {
  std::string name;  // upper-cased
  std::string text;  // as declared
  const Type* type = nullptr;
  uint32_t off = 0;
  int64_t initial_call_off = -1;  // absolute offset of its `Initial_Call : BOOL` input, or -1
};

/// Walks `a.b[1, 2].c` (upper-case; a leading member name needs no '.') from a value of type
/// t at byte offset `off`: the member's type and offset, or nullopt. In-outs are not followed.
std::optional<std::pair<const Type*, uint32_t>> WalkPath(const Type* t, uint32_t off,
                                                         std::string_view up);

/// Registers of one elementary leaf: 8/16-bit 1, 32-bit (and TIME, enumerations) 2, 64-bit 4;
/// 0 for BOOL (no register form).
int LeafWords(TK k);
/// Registers of one leaf: LeafWords(kind), or for a STRING/WSTRING its S7 bytes, two a register.
int LeafWords(const VariantLeaf& l);

}  // namespace hils::plc::st

namespace hils::plc {

class CompiledProgram {
 public:
  std::vector<SourceFile> files;
  std::vector<st::Loc> locs;  // indexed by node loc ids
  std::deque<st::Type> types;
  std::vector<st::Unit> units;  // ASTs referenced by FuncCode::pou
  std::vector<std::unique_ptr<st::FbCode>> fb_codes;
  std::vector<std::unique_ptr<st::FuncCode>> funcs;
  std::vector<st::Member> globals;  // absolute offsets
  const st::Type* root = nullptr;
  uint32_t root_off = 0;
  int64_t root_initial_call_off = -1;  // see ObInstance
  std::vector<st::ObInstance> obs;     // every ORGANIZATION_BLOCK, the root included
  std::deque<st::SystemBlockType> system_types;
  std::deque<st::VariantActual> variants;
  uint32_t mem_size = 0;
  std::vector<uint8_t> image;  // initial memory
  std::vector<std::pair<uint32_t, uint32_t>> retain_ranges;
  /// Absolute offset of each S7 area (index st::S7Area: %I, %Q, %M; st::kS7AreaSize bytes each,
  /// byte n of the area = IBn / QBn / MBn) and the PLC tags of the .csv sources.
  uint32_t area_off[3] = {0, 0, 0};
  bool has_areas = false;  // false: the sources address no area and have no tag table
  std::vector<st::PlcTag> tags;

  Diagnostic MakeDiagnostic(const st::Loc& loc, const std::string& code,
                            const std::string& severity, const std::string& message) const;
};

}  // namespace hils::plc
