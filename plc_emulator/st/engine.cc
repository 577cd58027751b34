// ProgramInstance (scan, variable access, JSON) and diagnostics rendering.
#include "plc_emulator/st/engine.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "plc_emulator/st/area_nodes.h"
#include "plc_emulator/st/datetime.h"
#include "plc_emulator/st/nodes.h"
#include "plc_emulator/st/parser.h"
#include "plc_emulator/st/strings.h"
#include "plc_emulator/st/vm.h"

namespace hils::plc {

using st::Member;
using st::TK;
using st::Type;

std::string Diagnostic::Render() const {
  std::string out;
  if (!file.empty()) {
    // col 0: a diagnostic of a whole line (a PLC tag table row): "file:line: ", no caret.
    out +=
        file + ":" + std::to_string(line) + ":" + (col > 0 ? std::to_string(col) + ":" : "") + " ";
  }
  out += severity + "[" + code + "]: " + message + "\n";
  if (line > 0 && col <= 0) {
    out += source_line + "\n";
  } else if (line > 0) {
    out += source_line + "\n";
    std::string caret;
    for (int i = 1; i < col && i - 1 < static_cast<int>(source_line.size()); ++i) {
      caret += source_line[i - 1] == '\t' ? '\t' : ' ';
    }
    caret += '^';
    int avail = static_cast<int>(source_line.size()) - col;
    for (int i = 1; i < length && i <= avail; ++i) caret += '~';
    out += caret + "\n";
  }
  return out;
}

CompileError::CompileError(std::vector<Diagnostic> diagnostics)
    : diagnostics_(std::move(diagnostics)) {
  for (const Diagnostic& d : diagnostics_) what_ += d.Render();
}

SourceFile ReadSourceFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read source file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return SourceFile{path, ss.str()};
}

Diagnostic CompiledProgram::MakeDiagnostic(const st::Loc& loc, const std::string& code,
                                           const std::string& severity,
                                           const std::string& message) const {
  Diagnostic d;
  d.code = code;
  d.severity = severity;
  d.message = message;
  if (loc.file >= 0 && loc.file < static_cast<int>(files.size()) && loc.line > 0) {
    d.file = files[loc.file].path;
    d.line = loc.line;
    d.col = loc.col;
    d.length = loc.len;
    const std::string& text = files[loc.file].text;
    size_t pos = 0;
    for (int l = 1; l < loc.line && pos != std::string::npos; ++l) {
      pos = text.find('\n', pos);
      if (pos != std::string::npos) ++pos;
    }
    if (pos != std::string::npos) {
      size_t end = text.find('\n', pos);
      d.source_line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      if (!d.source_line.empty() && d.source_line.back() == '\r') d.source_line.pop_back();
    }
  }
  return d;
}

namespace {

std::string Upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

std::string FormatTime(int64_t ns) {
  if (ns == 0) return "T#0s";
  std::string out = "T#";
  uint64_t u;
  if (ns < 0) {
    out += "-";
    u = static_cast<uint64_t>(0) - static_cast<uint64_t>(ns);
  } else {
    u = static_cast<uint64_t>(ns);
  }
  struct Unit {
    const char* name;
    uint64_t ns;
  };
  static const Unit kUnits[] = {{"d", 86400000000000ull},
                                {"h", 3600000000000ull},
                                {"m", 60000000000ull},
                                {"s", 1000000000ull},
                                {"ms", 1000000ull},
                                {"us", 1000ull},
                                {"ns", 1ull}};
  for (const Unit& un : kUnits) {
    if (u >= un.ns) {
      out += std::to_string(u / un.ns) + un.name;
      u %= un.ns;
    }
  }
  return out;
}

template <class R>
std::string FormatReal(R v) {
  if (std::isnan(v)) return "\"NaN\"";
  if (std::isinf(v)) return v > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

// A JSON string of UTF-8 text: '"', '\\' and control characters escaped.
std::string JsonEscape(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (c == '\n') {
      o += "\\n";
    } else if (c == '\r') {
      o += "\\r";
    } else if (c == '\t') {
      o += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", u);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

// Raw elementary value at p as int64 bit pattern / double.
int64_t LoadInt(TK k, const uint8_t* p) {
  return st::WithScalar(k, [&]<class T, class V>() -> int64_t {
    if constexpr (std::is_floating_point_v<T>) {
      return static_cast<int64_t>(st::Ld<T>(p));
    } else {
      return static_cast<int64_t>(st::Ld<T>(p));
    }
  });
}
double LoadDouble(TK k, const uint8_t* p) {
  if (k == TK::kTime) return static_cast<double>(st::Ld<int64_t>(p)) / 1e6;  // ms, as TIME_TO_LREAL
  return st::WithScalar(k, [&]<class T, class V>() -> double {
    if constexpr (std::is_same_v<T, uint64_t>) {
      return static_cast<double>(st::Ld<T>(p));
    } else {
      return static_cast<double>(st::Ld<T>(p));
    }
  });
}
void StoreInt(TK k, uint8_t* p, int64_t v) {
  st::WithScalar(k, [&]<class T, class V>() {
    if constexpr (std::is_same_v<T, uint8_t> && std::is_same_v<V, bool>) {
      st::St<T>(p, v != 0);
    } else {
      st::St<T>(p, static_cast<T>(v));
    }
    return 0;
  });
}
void StoreDouble(TK k, uint8_t* p, double v) {
  if (k == TK::kReal) {
    st::St<float>(p, static_cast<float>(v));
  } else if (k == TK::kLReal) {
    st::St<double>(p, v);
  } else if (k == TK::kBool) {
    st::St<uint8_t>(p, v != 0);
  } else if (k == TK::kTime) {
    st::St<int64_t>(p, st::FnRToTime<double>::Do(v));
  } else {
    int64_t i = st::WithScalar(k, [&]<class T, class V>() -> int64_t {
      if constexpr (std::is_integral_v<T>) {
        return st::FnRToI<T, double>::Do(v);
      } else {
        return 0;
      }
    });
    StoreInt(k, p, i);
  }
}

struct Resolved {
  const Type* type = nullptr;
  uint32_t offset = 0;
  uint8_t form = 0;  // VarHandle::form
};

const Type* ElemType(const CompiledProgram& p, const char* name) {
  for (const Type& t : p.types) {
    if (st::IsElementary(t.kind) && t.name == name) return &t;
  }
  return nullptr;
}

std::optional<Resolved> TagPlace(const CompiledProgram& p, const st::PlcTag& t) {
  Resolved r{t.type, t.offset, 0};
  if (t.addr.width == 'X') {
    r.form = static_cast<uint8_t>(VarHandle::kBitForm | t.addr.bit);
  } else if (t.addr.Size() > 1) {
    r.form = VarHandle::kBigEndianForm;
  }
  (void)p;
  return r;
}

// "%IW64", "%I0.0": the area location; a PLC tag by name ("Name" quoted or not); else
// "a.b[1,2].c" against the root program type, then the globals (DATA_BLOCKs included), then the
// tags.
std::optional<Resolved> ResolvePath(const CompiledProgram& p, std::string_view path);

// A slice ".%X3" / ".%B0" / ".%W1" / ".%D0" of an elementary location (docs/scl_memory_areas.md).
std::optional<Resolved> ApplySlice(const CompiledProgram& p, Resolved r, std::string_view seg) {
  const auto sl = st::ParseSlice(seg);
  const TK k = r.type->kind;
  if (!sl || (r.form & VarHandle::kBitForm) || !(st::IsBits(k) || st::IsInt(k))) {
    return std::nullopt;
  }
  const auto [w, n] = *sl;
  const int width = st::BitWidth(k);
  const int unit = w == 'X' ? 1 : w == 'B' ? 8 : w == 'W' ? 16 : 32;
  if (n >= width / unit) return std::nullopt;
  const uint32_t size = static_cast<uint32_t>(width / 8);
  const bool be = r.form == VarHandle::kBigEndianForm;
  if (w == 'X') {
    r.offset += be ? size - 1 - static_cast<uint32_t>(n / 8) : st::NativeByteOfBit(size, n);
    r.form = static_cast<uint8_t>(VarHandle::kBitForm | (n % 8));
    r.type = ElemType(p, "BOOL");
  } else {
    const uint32_t sub = static_cast<uint32_t>(unit / 8);
    const bool from_top = be || std::endian::native == std::endian::big;
    r.offset +=
        from_top ? size - sub * static_cast<uint32_t>(n + 1) : sub * static_cast<uint32_t>(n);
    r.form = be && sub > 1 ? VarHandle::kBigEndianForm : 0;
    r.type = ElemType(p, w == 'B' ? "BYTE" : w == 'W' ? "WORD" : "DWORD");
  }
  if (!r.type) return std::nullopt;
  return r;
}

std::optional<Resolved> ResolvePath(const CompiledProgram& p, std::string_view path) {
  if (const size_t sp = path.find(".%"); sp != std::string_view::npos) {  // "w.%X3", "%MW0.%B1"
    auto r = ResolvePath(p, path.substr(0, sp));
    std::string_view rest = path.substr(sp + 1);
    while (r && !rest.empty()) {
      const size_t dot = rest.find('.');
      r = ApplySlice(p, *r, rest.substr(0, dot));
      rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
    }
    if (r && !st::IsElementary(r->type->kind)) return std::nullopt;
    return r;
  }
  if (!path.empty() && path[0] == '%') {
    const st::S7AddressParse a = st::ParseS7Address(path);
    if (!a.addr || !p.has_areas) return std::nullopt;
    const char* tn = a.addr->width == 'X'   ? "BOOL"
                     : a.addr->width == 'B' ? "BYTE"
                     : a.addr->width == 'W' ? "WORD"
                                            : "DWORD";
    Resolved r{ElemType(p, tn), p.area_off[static_cast<int>(a.addr->area)] + a.addr->byte, 0};
    if (a.addr->width == 'X') {
      r.form = static_cast<uint8_t>(VarHandle::kBitForm | a.addr->bit);
    } else if (a.addr->Size() > 1) {
      r.form = VarHandle::kBigEndianForm;
    }
    if (!r.type) return std::nullopt;
    return r;
  }
  if (path.size() >= 2 && path.front() == '"' && path.back() == '"') {
    const std::string name = Upper(path.substr(1, path.size() - 2));
    for (const st::PlcTag& t : p.tags) {
      if (t.name == name) return TagPlace(p, t);
    }
    path = path.substr(1, path.size() - 2);  // "DB" quoted
  }
  std::string up = Upper(path);
  size_t i = 0;
  while (i < up.size() && (std::isalnum(static_cast<unsigned char>(up[i])) || up[i] == '_')) ++i;
  std::string first = up.substr(0, i);
  if (first.empty()) return std::nullopt;
  const Member* m = p.root->Find(first);
  uint32_t base = p.root_off;
  if (!m) {
    for (const Member& g : p.globals) {
      if (g.name == first) m = &g;
    }
    if (!m) {
      for (const st::PlcTag& t : p.tags) {
        if (t.name == up) return TagPlace(p, t);
      }
      return std::nullopt;
    }
    base = 0;
  }
  if (m->section == st::Section::kInOut) return std::nullopt;
  auto r = st::WalkPath(m->type, base + m->offset, std::string_view(up).substr(i));
  if (!r) return std::nullopt;
  return Resolved{r->first, r->second};
}

// A location of VarHandle::form != 0 as the native value of kind k in buf (8 bytes), and back.
void Unpack(TK k, uint8_t form, const uint8_t* p, uint8_t* buf) {
  std::memset(buf, 0, 8);
  if (form & VarHandle::kBitForm) {
    buf[0] = static_cast<uint8_t>((p[0] >> (form & 7)) & 1);
  } else if (k == TK::kTime) {
    st::St<int64_t>(buf, st::FnMsToTime::Do(st::LdBe<int32_t>(p)));
  } else {
    st::WithScalar(k, [&]<class T, class V>() {
      st::St<T>(buf, st::LdBe<T>(p));
      return 0;
    });
  }
}
void Pack(TK k, uint8_t form, const uint8_t* buf, uint8_t* p) {
  if (form & VarHandle::kBitForm) {
    const uint8_t mask = static_cast<uint8_t>(1u << (form & 7));
    p[0] = buf[0] ? static_cast<uint8_t>(p[0] | mask) : static_cast<uint8_t>(p[0] & ~mask);
  } else if (k == TK::kTime) {
    st::StBe<int32_t>(p, static_cast<int32_t>(st::FnTimeToMs<int32_t>::Do(st::Ld<int64_t>(buf))));
  } else {
    st::WithScalar(k, [&]<class T, class V>() {
      st::StBe<T>(p, st::Ld<T>(buf));
      return 0;
    });
  }
}

void WriteJson(std::string& out, const Type* t, const uint8_t* p, int indent);

void WriteMembers(std::string& out, const Type* t, const uint8_t* p, int indent,
                  const std::vector<Member>* extra, const uint8_t* mem) {
  std::string pad(indent + 2, ' ');
  bool first = true;
  out += "{";
  auto emit = [&](const Member& m, const uint8_t* base) {
    if (m.hidden || m.section == st::Section::kInOut || m.section == st::Section::kTemp) return;
    out += first ? "\n" : ",\n";
    first = false;
    out += pad + JsonEscape(m.text) + ": ";
    WriteJson(out, m.type, base + m.offset, indent + 2);
  };
  for (const Member& m : t->members) emit(m, p);
  if (extra) {
    for (const Member& g : *extra) emit(g, mem);
  }
  if (!first) {
    out += '\n';
    out.append(static_cast<size_t>(indent), ' ');
  }
  out += '}';
}

void WriteArray(std::string& out, const Type* t, const uint8_t* p, size_t dim, int indent) {
  const int64_t n = t->dims[dim].second - t->dims[dim].first + 1;
  out += "[";
  for (int64_t i = 0; i < n; ++i) {
    if (i) out += ", ";
    const uint8_t* q = p + static_cast<uint64_t>(i) * t->strides[dim];
    if (dim + 1 < t->dims.size()) {
      WriteArray(out, t, q, dim + 1, indent);
    } else {
      WriteJson(out, t->elem, q, indent);
    }
  }
  out += "]";
}

void WriteJson(std::string& out, const Type* t, const uint8_t* p, int indent) {
  switch (t->kind) {
    case TK::kBool:
      out += st::Ld<uint8_t>(p) ? "true" : "false";
      return;
    case TK::kReal:
      out += FormatReal(st::Ld<float>(p));
      return;
    case TK::kLReal:
      out += FormatReal(st::Ld<double>(p));
      return;
    case TK::kTime:
      out += JsonEscape(FormatTime(st::Ld<int64_t>(p)));
      return;
    case TK::kTod:
      out += JsonEscape(st::FormatTod(st::Ld<uint32_t>(p)));
      return;
    case TK::kDate:
      out += JsonEscape(st::FormatDate(st::Ld<uint16_t>(p)));
      return;
    case TK::kEnum: {
      int32_t v = st::Ld<int32_t>(p);
      for (const auto& [name, val] : t->enumerators) {
        if (val == v) {
          out += JsonEscape(name);
          return;
        }
      }
      out += std::to_string(v);
      return;
    }
    case TK::kArray:
      WriteArray(out, t, p, 0, indent);
      return;
    case TK::kString:
    case TK::kWString:
      out += JsonEscape(st::StrToUtf8(t->kind, p));
      return;
    case TK::kStruct:
    case TK::kFb:
      WriteMembers(out, t, p, indent, nullptr, nullptr);
      return;
    default:
      if (st::IsU64(t->kind)) {
        out += std::to_string(st::Ld<uint64_t>(p));
      } else {
        out += std::to_string(LoadInt(t->kind, p));
      }
  }
}

std::string TypeNameOf(const Type* t) { return t->name; }

}  // namespace

namespace st {

std::optional<std::pair<const Type*, uint32_t>> WalkPath(const Type* t, uint32_t off,
                                                         std::string_view up) {
  size_t i = 0;
  auto ident = [&]() {
    size_t b = i;
    while (i < up.size() && (std::isalnum(static_cast<unsigned char>(up[i])) || up[i] == '_')) ++i;
    return std::string(up.substr(b, i - b));
  };
  auto skip_ws = [&] {
    while (i < up.size() && up[i] == ' ') ++i;
  };
  // A leading member name needs no '.' ("InterfaceId" relative to a DataArea's actual).
  bool member_next = !up.empty() && up[0] != '.' && up[0] != '[';
  while (i < up.size() || member_next) {
    if (member_next) {
      member_next = false;
      if (t->kind != TK::kStruct && t->kind != TK::kFb) return std::nullopt;
      const Member* mm = t->Find(ident());
      if (!mm || mm->section == Section::kInOut) return std::nullopt;
      off += mm->offset;
      t = mm->type;
    } else if (up[i] == '.') {
      ++i;
      member_next = true;
    } else if (up[i] == '[') {
      ++i;
      if (t->kind != TK::kArray) return std::nullopt;
      for (size_t d = 0; d < t->dims.size(); ++d) {
        skip_ws();
        const char* b = up.data() + i;
        int64_t v = 0;
        auto res = std::from_chars(b, up.data() + up.size(), v);
        if (res.ec != std::errc()) return std::nullopt;
        i += static_cast<size_t>(res.ptr - b);
        if (v < t->dims[d].first || v > t->dims[d].second) return std::nullopt;
        off += static_cast<uint32_t>(v - t->dims[d].first) * t->strides[d];
        skip_ws();
        if (d + 1 < t->dims.size()) {
          if (i >= up.size() || up[i] != ',') return std::nullopt;
          ++i;
        }
      }
      if (i >= up.size() || up[i] != ']') return std::nullopt;
      ++i;
      t = t->elem;
    } else {
      return std::nullopt;
    }
  }
  return std::make_pair(t, off);
}

}  // namespace st

ProgramInstance::ProgramInstance(std::shared_ptr<const CompiledProgram> program)
    : program_(std::move(program)) {
  memory_.assign((program_->mem_size + 7) / 8 + 1, 0);
  if (!program_->image.empty()) {
    std::memcpy(memory_.data(), program_->image.data(), program_->image.size());
  }
}

ProgramInstance::~ProgramInstance() = default;

bool ProgramInstance::Scan(int64_t now_ns) {
  return Execute(program_->root, program_->root_off, program_->root_initial_call_off, now_ns);
}

bool ProgramInstance::RunBlock(std::string_view ob_name, int64_t now_ns) {
  if (stopped_) return false;
  const std::string up = Upper(ob_name);
  for (const st::ObInstance& ob : program_->obs) {
    if (ob.name == up) return Execute(ob.type, ob.off, ob.initial_call_off, now_ns);
  }
  stopped_ = true;
  fault_ = program_->MakeDiagnostic(
      st::Loc{}, "ST106", "fault",
      "no ORGANIZATION_BLOCK '" + std::string(ob_name) + "' in the program (PLC in STOP)");
  return false;
}

bool ProgramInstance::Execute(const st::Type* block, uint32_t off, int64_t initial_call_off,
                              int64_t now_ns) {
  if (stopped_) return false;
  st::Ctx c;
  c.mem = reinterpret_cast<uint8_t*>(memory_.data());
  c.self = c.mem + off;
  c.now_ns = now_ns;
  c.budget = c.budget_limit = loop_budget_;
  c.services = services_;
  try {
    block->code->Run(c);
    if (initial_call_off >= 0) c.mem[initial_call_off] = 0;  // OB's Initial_Call: first run only
  } catch (const st::Fault& f) {
    stopped_ = true;
    const st::Loc& loc = program_->locs[f.loc < program_->locs.size() ? f.loc : 0];
    fault_ = program_->MakeDiagnostic(loc, f.code, "fault", f.message + " (PLC in STOP)");
    return false;
  } catch (const std::exception& e) {
    stopped_ = true;
    fault_ =
        program_->MakeDiagnostic(st::Loc{}, "ST199", "fault", std::string("internal: ") + e.what());
    return false;
  }
  return true;
}

void ProgramInstance::Restart() {
  std::vector<uint64_t> old = memory_;
  if (!program_->image.empty()) {
    std::memcpy(memory_.data(), program_->image.data(), program_->image.size());
  }
  const uint8_t* src = reinterpret_cast<const uint8_t*>(old.data());
  uint8_t* dst = reinterpret_cast<uint8_t*>(memory_.data());
  for (const auto& [off, size] : program_->retain_ranges) std::memcpy(dst + off, src + off, size);
  stopped_ = false;
  fault_.reset();
}

std::optional<VarHandle> ProgramInstance::Resolve(std::string_view path) const {
  auto r = ResolvePath(*program_, path);
  if (!r || !st::IsElementary(r->type->kind)) return std::nullopt;
  return VarHandle{r->offset, static_cast<uint8_t>(r->type->kind), r->form};
}

// Handles of S7 area locations (form != 0) go through a native copy of the value; ordinary
// variables pay one predictable branch.
// Handles of an area bit or a big-endian area location go through these, out of line: the
// staging buffer would otherwise give the fast path a stack frame (and a stack-protector check)
// on every call, which bench/st_bench measured on the soft-PLC's per-cycle SetReal/GetReal.
namespace {
[[gnu::noinline]] double GetRealForm(TK k, uint8_t form, const uint8_t* p) {
  alignas(8) uint8_t buf[8];
  Unpack(k, form, p, buf);
  return LoadDouble(k, buf);
}
[[gnu::noinline]] void SetRealForm(TK k, uint8_t form, uint8_t* p, double v) {
  alignas(8) uint8_t buf[8];
  StoreDouble(k, buf, v);
  Pack(k, form, buf, p);
}
[[gnu::noinline]] int64_t GetIntForm(TK k, uint8_t form, const uint8_t* p) {
  alignas(8) uint8_t buf[8];
  Unpack(k, form, p, buf);
  return LoadInt(k, buf);
}
[[gnu::noinline]] void SetIntForm(TK k, uint8_t form, uint8_t* p, int64_t v) {
  alignas(8) uint8_t buf[8];
  StoreInt(k, buf, v);
  Pack(k, form, buf, p);
}
}  // namespace

double ProgramInstance::GetReal(VarHandle h) const {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(memory_.data()) + h.offset;
  if (h.form != 0) [[unlikely]] {
    return GetRealForm(static_cast<TK>(h.kind), h.form, p);
  }
  return LoadDouble(static_cast<TK>(h.kind), p);
}
void ProgramInstance::SetReal(VarHandle h, double v) {
  uint8_t* p = reinterpret_cast<uint8_t*>(memory_.data()) + h.offset;
  if (h.form != 0) [[unlikely]] {
    SetRealForm(static_cast<TK>(h.kind), h.form, p, v);
    return;
  }
  StoreDouble(static_cast<TK>(h.kind), p, v);
}
bool ProgramInstance::GetBool(VarHandle h) const { return GetInt(h) != 0; }
void ProgramInstance::SetBool(VarHandle h, bool v) { SetInt(h, v ? 1 : 0); }
int64_t ProgramInstance::GetInt(VarHandle h) const {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(memory_.data()) + h.offset;
  if (h.form != 0) [[unlikely]] {
    return GetIntForm(static_cast<TK>(h.kind), h.form, p);
  }
  return LoadInt(static_cast<TK>(h.kind), p);
}
void ProgramInstance::SetInt(VarHandle h, int64_t v) {
  uint8_t* p = reinterpret_cast<uint8_t*>(memory_.data()) + h.offset;
  if (h.form != 0) [[unlikely]] {
    SetIntForm(static_cast<TK>(h.kind), h.form, p, v);
    return;
  }
  StoreInt(static_cast<TK>(h.kind), p, v);
}

std::optional<Value> ProgramInstance::Get(std::string_view path) const {
  auto r = ResolvePath(*program_, path);
  if (r && st::IsString(r->type->kind)) {
    return Value(
        st::StrToUtf8(r->type->kind, reinterpret_cast<const uint8_t*>(memory_.data()) + r->offset));
  }
  if (!r || !st::IsElementary(r->type->kind)) return std::nullopt;
  const uint8_t* p = reinterpret_cast<const uint8_t*>(memory_.data()) + r->offset;
  const TK k = r->type->kind;
  alignas(8) uint8_t buf[8];
  if (r->form != 0) {
    Unpack(k, r->form, p, buf);
    p = buf;
  }
  if (k == TK::kBool) return Value(st::Ld<uint8_t>(p) != 0);
  if (k == TK::kReal) return Value(static_cast<double>(st::Ld<float>(p)));
  if (k == TK::kLReal) return Value(st::Ld<double>(p));
  if (k == TK::kTime) return Value(FormatTime(st::Ld<int64_t>(p)));
  if (k == TK::kTod) return Value(st::FormatTod(st::Ld<uint32_t>(p)));
  if (k == TK::kDate) return Value(st::FormatDate(st::Ld<uint16_t>(p)));
  if (k == TK::kEnum) {
    int32_t v = st::Ld<int32_t>(p);
    for (const auto& [name, val] : r->type->enumerators) {
      if (val == v) return Value(name);
    }
    return Value(static_cast<int64_t>(v));
  }
  if (st::IsSignedInt(k)) return Value(LoadInt(k, p));
  return Value(static_cast<uint64_t>(LoadInt(k, p)));
}

namespace {
bool SetAt(const Type* type, uint8_t* p, const Value& v);
}  // namespace

bool ProgramInstance::Set(std::string_view path, const Value& v) {
  auto r = ResolvePath(*program_, path);
  if (r && st::IsString(r->type->kind)) {  // as an assignment: truncated to the max length
    uint8_t* p = reinterpret_cast<uint8_t*>(memory_.data()) + r->offset;
    std::string text;
    if (const std::string* s = std::get_if<std::string>(&v)) {
      text = *s;
    } else if (const bool* b = std::get_if<bool>(&v)) {
      text = *b ? "TRUE" : "FALSE";
    } else if (const int64_t* i = std::get_if<int64_t>(&v)) {
      text = std::to_string(*i);
    } else if (const uint64_t* u = std::get_if<uint64_t>(&v)) {
      text = std::to_string(*u);
    } else {
      char buf[64];
      auto res = std::to_chars(buf, buf + sizeof(buf), std::get<double>(v));
      text.assign(buf, res.ptr);
    }
    return st::StrFromUtf8(r->type->kind, p, text);
  }
  if (!r || !st::IsElementary(r->type->kind)) return false;
  uint8_t* target = reinterpret_cast<uint8_t*>(memory_.data()) + r->offset;
  if (r->form == 0) return SetAt(r->type, target, v);
  alignas(8) uint8_t buf[8];
  Unpack(r->type->kind, r->form, target, buf);
  if (!SetAt(r->type, buf, v)) return false;
  Pack(r->type->kind, r->form, buf, target);
  return true;
}

namespace {

bool SetAt(const Type* type, uint8_t* p, const Value& v) {
  const TK k = type->kind;
  if (const std::string* s = std::get_if<std::string>(&v)) {
    std::string u = Upper(*s);
    if (k == TK::kEnum) {
      for (const auto& [name, val] : type->enumerators) {
        if (Upper(name) == u || Upper(type->name) + "#" + Upper(name) == u) {
          st::St<int32_t>(p, static_cast<int32_t>(val));
          return true;
        }
      }
      return false;
    }
    if (k == TK::kBool && (u == "TRUE" || u == "FALSE")) {
      st::St<uint8_t>(p, u == "TRUE");
      return true;
    }
    if (k == TK::kTime) {
      try {
        auto toks = st::Lex(*s, 0);
        bool neg = false;
        size_t i = 0;
        if (toks.size() > 1 && toks[0].kind == st::Tok::kOp && toks[0].text == "-") {
          neg = true;
          i = 1;
        }
        if (toks.size() == i + 2 && toks[i].kind == st::Tok::kTime && toks[i].upper != "TOD" &&
            toks[i].upper != "DATE") {
          st::St<int64_t>(p, neg ? -toks[i].time_ns : toks[i].time_ns);
          return true;
        }
      } catch (const st::StError&) {
      }
      return false;
    }
    if (st::IsDateTime(k)) {  // "TOD#12:30:00.5", "D#2026-12-21"
      try {
        auto toks = st::Lex(*s, 0);
        if (toks.size() == 2 && toks[0].kind == st::Tok::kTime &&
            toks[0].upper == (k == TK::kTod ? "TOD" : "DATE")) {
          StoreInt(k, p, toks[0].time_ns);
          return true;
        }
      } catch (const st::StError&) {
      }
      return false;
    }
    // Numeric text.
    const char* b = s->data();
    const char* e = b + s->size();
    int64_t iv = 0;
    auto ri = std::from_chars(b, e, iv);
    if (ri.ec == std::errc() && ri.ptr == e) {
      if (st::IsReal(k)) {
        StoreDouble(k, p, static_cast<double>(iv));
      } else {
        StoreInt(k, p, k == TK::kTime ? iv * 1000000 : iv);
      }
      return true;
    }
    uint64_t uv = 0;
    auto ru = std::from_chars(b, e, uv);
    if (ru.ec == std::errc() && ru.ptr == e) {
      StoreInt(k, p, static_cast<int64_t>(uv));
      return true;
    }
    double dv = 0;
    auto rd = std::from_chars(b, e, dv);
    if (rd.ec == std::errc() && rd.ptr == e) {
      StoreDouble(k, p, dv);
      return true;
    }
    return false;
  }
  if (k == TK::kEnum) {
    int64_t iv;
    if (const int64_t* x = std::get_if<int64_t>(&v)) {
      iv = *x;
    } else if (const uint64_t* y = std::get_if<uint64_t>(&v)) {
      iv = static_cast<int64_t>(*y);
    } else {
      return false;
    }
    for (const auto& [name, val] : type->enumerators) {
      if (val == iv) {
        st::St<int32_t>(p, static_cast<int32_t>(iv));
        return true;
      }
    }
    return false;
  }
  if (const bool* x = std::get_if<bool>(&v)) {
    StoreInt(k, p, *x ? (k == TK::kTime ? 1000000 : 1) : 0);
    if (st::IsReal(k)) StoreDouble(k, p, *x ? 1.0 : 0.0);
  } else if (const int64_t* x = std::get_if<int64_t>(&v)) {
    if (st::IsReal(k)) {
      StoreDouble(k, p, static_cast<double>(*x));
    } else {
      StoreInt(k, p, k == TK::kTime ? *x * 1000000 : *x);
    }
  } else if (const uint64_t* x = std::get_if<uint64_t>(&v)) {
    if (st::IsReal(k)) {
      StoreDouble(k, p, static_cast<double>(*x));
    } else {
      StoreInt(k, p,
               k == TK::kTime ? static_cast<int64_t>(*x * 1000000) : static_cast<int64_t>(*x));
    }
  } else if (const double* x = std::get_if<double>(&v)) {
    StoreDouble(k, p, k == TK::kTime ? *x : *x);
  }
  return true;
}

}  // namespace

std::vector<VariableInfo> ProgramInstance::Variables() const {
  std::vector<VariableInfo> out;
  auto add = [&](const Member& m) {
    if (m.hidden) return;
    const char* sec = "VAR";
    switch (m.section) {
      case st::Section::kInput:
        sec = "VAR_INPUT";
        break;
      case st::Section::kOutput:
        sec = "VAR_OUTPUT";
        break;
      case st::Section::kInOut:
        sec = "VAR_IN_OUT";
        break;
      case st::Section::kTemp:
        sec = "VAR_TEMP";
        break;
      case st::Section::kGlobal:
        sec = "VAR_GLOBAL";
        break;
      default:
        break;
    }
    if (m.db) sec = "DATA_BLOCK";
    out.push_back(VariableInfo{m.text, TypeNameOf(m.type), sec, m.constant, m.retain});
  };
  for (const Member& m : program_->root->members) add(m);
  for (const Member& g : program_->globals) add(g);
  for (const st::PlcTag& t : program_->tags) {
    out.push_back(VariableInfo{t.text, TypeNameOf(t.type), "PLC_TAG", false, false});
  }
  return out;
}

std::string ProgramInstance::ToJson() const {
  std::string out;
  const uint8_t* mem = reinterpret_cast<const uint8_t*>(memory_.data());
  WriteMembers(out, program_->root, mem + program_->root_off, 0, &program_->globals, mem);
  if (!program_->tags.empty()) {  // reopen the object: the PLC tags follow, by table order
    out.pop_back();
    const bool empty = out == "{";
    if (!empty) out.pop_back();  // '\n'
    for (size_t i = 0; i < program_->tags.size(); ++i) {
      const st::PlcTag& t = program_->tags[i];
      const auto r = TagPlace(*program_, t);
      alignas(8) uint8_t buf[8];
      const uint8_t* p = mem + r->offset;
      if (r->form != 0) {
        Unpack(t.type->kind, r->form, p, buf);
        p = buf;
      }
      out += (empty && i == 0) ? "\n" : ",\n";
      out += "  " + JsonEscape(t.text) + ": ";
      WriteJson(out, t.type, p, 2);
    }
    out += "\n}";
  }
  return out + "\n";
}

}  // namespace hils::plc
