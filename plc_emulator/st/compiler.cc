// Semantic analysis and code generation: AST -> typed closure tree (nodes.h) + memory layout.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "plc_emulator/st/engine.h"
#include "plc_emulator/st/nodes.h"
#include "plc_emulator/st/parser.h"
#include "plc_emulator/st/stdlib.h"
#include "plc_emulator/st/vm.h"

namespace hils::plc::st {

int BitWidth(TK k) {
  switch (k) {
    case TK::kBool:
      return 1;
    case TK::kSInt:
    case TK::kUSInt:
    case TK::kByte:
      return 8;
    case TK::kInt:
    case TK::kUInt:
    case TK::kWord:
      return 16;
    case TK::kDInt:
    case TK::kUDInt:
    case TK::kDWord:
    case TK::kReal:
    case TK::kEnum:
      return 32;
    default:
      return 64;
  }
}

namespace {

using I128 = __int128;
constexpr int kDynBase = 3;

template <class F>
auto WithInt(TK k, F&& f) {
  switch (k) {
    case TK::kSInt:
      return f.template operator()<int8_t>();
    case TK::kInt:
      return f.template operator()<int16_t>();
    case TK::kDInt:
      return f.template operator()<int32_t>();
    case TK::kUSInt:
    case TK::kByte:
      return f.template operator()<uint8_t>();
    case TK::kUInt:
    case TK::kWord:
      return f.template operator()<uint16_t>();
    case TK::kUDInt:
    case TK::kDWord:
      return f.template operator()<uint32_t>();
    case TK::kULInt:
    case TK::kLWord:
      return f.template operator()<uint64_t>();
    case TK::kEnum:
      return f.template operator()<int32_t>();
    default:
      return f.template operator()<int64_t>();  // LINT, TIME
  }
}
template <class F>
auto WithReal(TK k, F&& f) {
  if (k == TK::kReal) return f.template operator()<float>();
  return f.template operator()<double>();
}

int EvalKind(TK k) {
  if (k == TK::kBool) return 0;
  if (k == TK::kReal) return 2;
  if (k == TK::kLReal) return 3;
  return 1;
}

I128 MinOf(TK k) {
  if (IsSignedInt(k)) return -(static_cast<I128>(1) << (BitWidth(k) - 1));
  return 0;
}
I128 MaxOf(TK k) {
  if (IsSignedInt(k)) return (static_cast<I128>(1) << (BitWidth(k) - 1)) - 1;
  return (static_cast<I128>(1) << BitWidth(k)) - 1;
}

std::string I128Str(I128 v) {
  if (v == 0) return "0";
  bool neg = v < 0;
  unsigned __int128 u =
      neg ? static_cast<unsigned __int128>(-v) : static_cast<unsigned __int128>(v);
  std::string s;
  while (u) {
    s += static_cast<char>('0' + static_cast<int>(u % 10));
    u /= 10;
  }
  if (neg) s += '-';
  std::reverse(s.begin(), s.end());
  return s;
}

uint32_t AlignUp(uint32_t v, uint32_t a) { return (v + a - 1) / a * a; }

/// A designated variable: base + constant offset, or a dynamic address (+ offset).
struct Place {
  const Type* type = nullptr;
  int base = kSelfBase;
  uint32_t off = 0;
  AddrUP dyn;
  bool writable = true;
  std::string name;
};

/// A typed expression under construction. type == nullptr: an untyped literal.
struct TExpr {
  const Type* type = nullptr;
  bool lit_real = false;
  I128 ival = 0;
  double rval = 0;
  ExprUP node;
  std::optional<Place> place;
  bool is_const = false;
  bool has_call = false;
  Loc loc;
  bool IsLit() const { return type == nullptr; }
};

struct Scope {
  const Type* self = nullptr;
  FuncCode* func = nullptr;
  bool init_mode = false;
  const Type* partial = nullptr;
  const std::vector<uint8_t>* partial_defaults = nullptr;
  int loops = 0;
  const Type* hint = nullptr;  // type of the assignment target, for all-literal SEL/MUX/MIN...
};

/// Conversion node; a conversion of a variable of the running instance reads it directly.
/// An integer conversion of an instance variable (ConvSelf<T0, int64, int64, F0>) followed by Fn
/// becomes one ConvSelf computing Fn(F0(x)).
template <class T0, class F0, class VT, class Fn>
bool ComposeConv(ExprUP& a) {
  if (auto* in = dynamic_cast<const ConvSelf<T0, int64_t, int64_t, F0>*>(a.get())) {
    auto n = std::make_unique<ConvSelf<T0, int64_t, VT, FnThen<F0, Fn>>>();
    n->off = in->off;
    a = std::move(n);
    return true;
  }
  return false;
}

template <class VF, class VT, class Fn>
ExprUP Cv(ExprUP a, TK from) {
  if constexpr (std::is_same_v<VF, int64_t>) {
    // TIME_TO_DINT / TIME_TO_INT, WORD_TO_INT / DWORD_TO_DINT of a variable, then Fn.
    if (ComposeConv<int64_t, FnTimeToMs<int32_t>, VT, Fn>(a) ||
        ComposeConv<int64_t, FnTimeToMs<int16_t>, VT, Fn>(a) ||
        ComposeConv<uint16_t, FnWrapI<int16_t>, VT, Fn>(a) ||
        ComposeConv<uint32_t, FnWrapI<int32_t>, VT, Fn>(a)) {
      return a;
    }
  }
  return WithScalar(from, [&]<class T, class V>() -> ExprUP {
    if constexpr (std::is_same_v<V, VF>) {
      if (auto* l = dynamic_cast<const LoadOff<T, V, kSelfBase>*>(a.get())) {
        auto n = std::make_unique<ConvSelf<T, VF, VT, Fn>>();
        n->off = l->off;
        return n;
      }
    }
    return std::make_unique<Conv<VF, VT, Fn>>(std::move(a));
  });
}

template <class V, bool U>
ExprUP MakeCmpV(COp o, ExprUP a, ExprUP b) {
  switch (o) {
    case COp::kEq:
      return std::make_unique<Cmp<V, COp::kEq, U>>(std::move(a), std::move(b));
    case COp::kNe:
      return std::make_unique<Cmp<V, COp::kNe, U>>(std::move(a), std::move(b));
    case COp::kLt:
      return std::make_unique<Cmp<V, COp::kLt, U>>(std::move(a), std::move(b));
    case COp::kGt:
      return std::make_unique<Cmp<V, COp::kGt, U>>(std::move(a), std::move(b));
    case COp::kLe:
      return std::make_unique<Cmp<V, COp::kLe, U>>(std::move(a), std::move(b));
    default:
      return std::make_unique<Cmp<V, COp::kGe, U>>(std::move(a), std::move(b));
  }
}

template <class R>
ExprUP MakeCmpRV(COp o, ExprUP a, ExprUP b) {
  switch (o) {
    case COp::kEq:
      return MakeCmpR<R, COp::kEq>(std::move(a), std::move(b));
    case COp::kNe:
      return MakeCmpR<R, COp::kNe>(std::move(a), std::move(b));
    case COp::kLt:
      return MakeCmpR<R, COp::kLt>(std::move(a), std::move(b));
    case COp::kGt:
      return MakeCmpR<R, COp::kGt>(std::move(a), std::move(b));
    case COp::kLe:
      return MakeCmpR<R, COp::kLe>(std::move(a), std::move(b));
    default:
      return MakeCmpR<R, COp::kGe>(std::move(a), std::move(b));
  }
}

class Compiler {
 public:
  explicit Compiler(CompiledProgram& p) : P(p) {}
  std::vector<Diagnostic> diags;

  void Run(const std::string& program) {
    ParseAll();
    if (!diags.empty()) return;
    MakeElementary();
    RegisterDecls();
    if (!diags.empty()) return;
    for (auto& [name, decl] : type_decls_) {
      Guard([&] { ResolveTypeDecl(*decl); });
    }
    LayoutGlobals();
    for (auto& [name, pou] : pous_) {
      if (pou->kind != PouKind::kFunction) Guard([&] { ResolveFb(*pou); });
    }
    for (auto& [name, pou] : pous_) {
      if (pou->kind == PouKind::kFunction) Guard([&] { LayoutFunction(*pou); });
    }
    if (!diags.empty()) return;
    for (auto& [name, pou] : pous_) {
      if (pou->kind == PouKind::kFunction) {
        FuncCode* f = funcs_[name];
        Scope s;
        s.func = f;
        f->body = CompileBlock(pou->body, s);
      } else {
        Type* t = fb_types_[name];
        Scope s;
        s.self = t;
        t->code->body = CompileBlock(pou->body, s);
        t->code->straight = !MayJump(t->code->body);
        t->code->chained = t->code->straight && Chain(t->code->body);
      }
    }
    CheckRecursion();
    if (!diags.empty()) return;
    std::string up = program;
    for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    auto it = pous_.find(up);
    if (it == pous_.end() || it->second->kind != PouKind::kProgram) {
      std::string avail;
      for (auto& [name, pou] : pous_) {
        if (pou->kind == PouKind::kProgram) avail += (avail.empty() ? "" : ", ") + pou->text;
      }
      Diagnostic d;
      d.code = "ST024";
      d.severity = "error";
      d.message = "PROGRAM '" + program + "' not found" +
                  (avail.empty() ? std::string(" (no PROGRAM in the sources)")
                                 : " (available: " + avail + ")");
      diags.push_back(d);
      return;
    }
    const Type* root = fb_types_[up];
    P.root = root;
    P.root_off = AllocMem(root->size, root->align);
    std::memcpy(P.image.data() + P.root_off, root->defaults.data(), root->size);
    P.mem_size = AlignUp(static_cast<uint32_t>(P.image.size()), 8);
    P.image.resize(P.mem_size);
    CollectRetain(root, P.root_off);
    for (const Member& g : P.globals) {
      if (g.retain) P.retain_ranges.emplace_back(g.offset, g.type->size);
    }
  }

 private:
  CompiledProgram& P;
  std::map<std::string, Type*> types_;
  std::map<std::string, const TypeDecl*> type_decls_;
  std::map<std::string, const Pou*> pous_;
  std::map<std::string, Type*> fb_types_;
  std::map<std::string, FuncCode*> funcs_;
  std::map<std::string, std::vector<std::pair<const Type*, int64_t>>> enumerators_;
  const Type* bool_t_ = nullptr;
  const Type* lint_t_ = nullptr;
  const Type* dint_t_ = nullptr;
  const Type* real_t_ = nullptr;
  const Type* lreal_t_ = nullptr;
  const Type* time_t_ = nullptr;

  [[noreturn]] static void Fail(const Loc& loc, const std::string& code, const std::string& msg) {
    throw StError{code, msg, loc};
  }
  void Report(const StError& e) {
    if (diags.size() < 50) diags.push_back(P.MakeDiagnostic(e.loc, e.code, "error", e.message));
  }
  template <class F>
  void Guard(F&& f) {
    try {
      f();
    } catch (const StError& e) {
      Report(e);
    }
  }
  uint32_t AddLoc(const Loc& l) {
    P.locs.push_back(l);
    return static_cast<uint32_t>(P.locs.size() - 1);
  }
  uint32_t AllocMem(uint32_t size, uint32_t align) {
    uint32_t off = AlignUp(static_cast<uint32_t>(P.image.size()), std::max<uint32_t>(align, 1));
    P.image.resize(off + size);
    return off;
  }
  Type* NewType() {
    P.types.emplace_back();
    return &P.types.back();
  }

  // ---------------------------------------------------------------- declarations
  void ParseAll() {
    P.units.resize(P.files.size());
    for (size_t i = 0; i < P.files.size(); ++i) {
      try {
        P.units[i] = Parse(Lex(P.files[i].text, static_cast<int>(i)));
      } catch (const StError& e) {
        Report(e);
      }
    }
  }

  void MakeElementary() {
    struct E {
      const char* name;
      TK k;
      uint32_t size;
    };
    static const E kTypes[] = {
        {"BOOL", TK::kBool, 1},   {"SINT", TK::kSInt, 1},   {"INT", TK::kInt, 2},
        {"DINT", TK::kDInt, 4},   {"LINT", TK::kLInt, 8},   {"USINT", TK::kUSInt, 1},
        {"UINT", TK::kUInt, 2},   {"UDINT", TK::kUDInt, 4}, {"ULINT", TK::kULInt, 8},
        {"BYTE", TK::kByte, 1},   {"WORD", TK::kWord, 2},   {"DWORD", TK::kDWord, 4},
        {"LWORD", TK::kLWord, 8}, {"REAL", TK::kReal, 4},   {"LREAL", TK::kLReal, 8},
        {"TIME", TK::kTime, 8}};
    for (const E& e : kTypes) {
      Type* t = NewType();
      t->kind = e.k;
      t->name = e.name;
      t->size = t->align = e.size;
      t->defaults.assign(e.size, 0);
      t->done = true;
      types_[e.name] = t;
    }
    types_["LTIME"] = types_["TIME"];
    bool_t_ = types_["BOOL"];
    lint_t_ = types_["LINT"];
    dint_t_ = types_["DINT"];
    real_t_ = types_["REAL"];
    lreal_t_ = types_["LREAL"];
    time_t_ = types_["TIME"];
  }

  void RegisterDecls() {
    std::map<std::string, Loc> seen;
    auto claim = [&](const std::string& name, const std::string& text, const Loc& loc) {
      if (types_.count(name) || IsReserved(name)) {
        Report(StError{"ST021", "'" + text + "' is a reserved name", loc});
        return false;
      }
      auto [it, fresh] = seen.emplace(name, loc);
      if (!fresh) {
        const Loc& o = it->second;
        Report(StError{"ST021",
                       "'" + text + "' is already declared at " + P.files[o.file].path + ":" +
                           std::to_string(o.line),
                       loc});
        return false;
      }
      return true;
    };
    for (const Unit& u : P.units) {
      for (const TypeDecl& t : u.types) {
        if (claim(t.name, t.text, t.loc)) type_decls_[t.name] = &t;
      }
      for (const Pou& p : u.pous) {
        if (claim(p.name, p.text, p.loc)) pous_[p.name] = &p;
      }
    }
  }

  const Type* FindElem(const std::string& upper) const {
    auto it = types_.find(upper);
    return it == types_.end() ? nullptr : it->second;
  }

  const Type* ResolveNamed(const std::string& name, const std::string& text, const Loc& loc) {
    if (const Type* t = FindElem(name)) return t;
    if (auto it = type_decls_.find(name); it != type_decls_.end())
      return ResolveTypeDecl(*it->second);
    if (auto it = pous_.find(name); it != pous_.end()) {
      if (it->second->kind == PouKind::kFunctionBlock) return ResolveFb(*it->second);
      Fail(loc, "ST022",
           "'" + text + "' is a " +
               (it->second->kind == PouKind::kProgram ? "PROGRAM" : "FUNCTION") + ", not a type");
    }
    Fail(loc, "ST022", "unknown type '" + text + "'");
  }

  const Type* ResolveType(const TypeSpec& s, Scope& cs) {
    switch (s.kind) {
      case TypeSpecKind::kNamed:
        return ResolveNamed(s.name, s.text, s.loc);
      case TypeSpecKind::kString:
        Fail(s.loc, "ST029", "STRING is not supported");
      case TypeSpecKind::kEnum:
        return MakeEnum("(" + s.enums.front().text + ", ...)", s, cs);
      case TypeSpecKind::kStruct: {
        Type* t = NewType();
        t->kind = TK::kStruct;
        t->name = "STRUCT";
        for (const VarDecl& f : s.fields) AddDecl(t, f, false);
        FinishComposite(t);
        return t;
      }
      case TypeSpecKind::kArray: {
        const Type* elem = ResolveType(*s.elem, cs);
        Type* t = NewType();
        t->kind = TK::kArray;
        t->elem = elem;
        std::string name = "ARRAY[";
        uint64_t count = 1;
        for (size_t i = 0; i < s.dims.size(); ++i) {
          int64_t lo = ConstInt(*s.dims[i].first, cs);
          int64_t hi = ConstInt(*s.dims[i].second, cs);
          if (hi < lo) {
            Fail(s.dims[i].first->loc, "ST050",
                 "array range " + std::to_string(lo) + ".." + std::to_string(hi) + " is empty");
          }
          t->dims.emplace_back(lo, hi);
          count *= static_cast<uint64_t>(hi - lo + 1);
          if (count * std::max<uint32_t>(elem->size, 1) > (64u << 20)) {
            Fail(s.loc, "ST050", "array larger than 64 MiB");
          }
          name += (i ? ", " : "") + std::to_string(lo) + ".." + std::to_string(hi);
        }
        t->name = name + "] OF " + elem->name;
        t->strides.resize(t->dims.size());
        uint32_t stride = elem->size;
        for (size_t i = t->dims.size(); i-- > 0;) {
          t->strides[i] = stride;
          stride *= static_cast<uint32_t>(t->dims[i].second - t->dims[i].first + 1);
        }
        t->size = static_cast<uint32_t>(count) * elem->size;
        t->align = elem->align;
        t->defaults.resize(t->size);
        for (uint64_t i = 0; i < count; ++i) {
          std::memcpy(t->defaults.data() + i * elem->size, elem->defaults.data(), elem->size);
        }
        t->done = true;
        return t;
      }
    }
    Fail(s.loc, "ST022", "bad type");
  }

  const Type* MakeEnum(const std::string& name, const TypeSpec& s, Scope& cs) {
    Type* t = NewType();
    t->kind = TK::kEnum;
    t->name = name;
    t->size = t->align = 4;
    int64_t next = 0;
    std::set<std::string> names;
    for (const EnumItem& e : s.enums) {
      if (e.value) next = ConstInt(*e.value, cs);
      if (!names.insert(e.name).second) {
        Fail(e.loc, "ST021", "enumerator '" + e.text + "' declared twice");
      }
      t->enumerators.emplace_back(e.text, next);
      enumerators_[e.name].emplace_back(t, next);
      ++next;
    }
    t->defaults.resize(4);
    St<int32_t>(t->defaults.data(), static_cast<int32_t>(t->enumerators.front().second));
    t->done = true;
    return t;
  }

  std::map<const TypeDecl*, const Type*> resolved_decls_;
  std::set<const TypeDecl*> resolving_;

  const Type* ResolveTypeDecl(const TypeDecl& d) {
    if (auto it = resolved_decls_.find(&d); it != resolved_decls_.end()) return it->second;
    if (!resolving_.insert(&d).second)
      Fail(d.loc, "ST025", "type '" + d.text + "' contains itself");
    Scope cs;
    cs.init_mode = true;
    Type* t = nullptr;
    if (d.spec->kind == TypeSpecKind::kStruct) {
      t = NewType();
      t->kind = TK::kStruct;
      t->name = d.text;
      resolved_decls_[&d] = t;  // allows pointer-free self reference to fail cleanly below
      resolved_decls_.erase(&d);
      for (const VarDecl& f : d.spec->fields) AddDecl(t, f, false);
      FinishComposite(t);
    } else if (d.spec->kind == TypeSpecKind::kEnum) {
      t = const_cast<Type*>(MakeEnum(d.text, *d.spec, cs));
    } else {
      const Type* base = ResolveType(*d.spec, cs);
      if (base->kind == TK::kFb) Fail(d.loc, "ST022", "a TYPE cannot alias a FUNCTION_BLOCK");
      t = NewType();
      *t = *base;
      if (IsElementary(base->kind)) t->name = d.text;
    }
    if (d.init) {
      Scope is;
      is.init_mode = true;
      ApplyInit(t, *d.init, t->defaults, 0, is);
    }
    resolving_.erase(&d);
    resolved_decls_[&d] = t;
    return t;
  }

  /// Adds one declared variable to a composite (struct, FB, function frame); t->size is the
  /// running offset until FinishComposite.
  void AddDecl(Type* t, const VarDecl& d, bool is_function) {
    if (d.section == Section::kExternal) {
      bool found = false;
      for (const Member& g : P.globals) found |= g.name == d.name;
      if (!found) Fail(d.loc, "ST020", "VAR_EXTERNAL '" + d.text + "' has no VAR_GLOBAL");
      return;
    }
    if (d.section == Section::kGlobal) {
      Fail(d.loc, "ST027", "VAR_GLOBAL belongs at the top level of a file, not inside a POU");
    }
    Scope cs;
    cs.init_mode = true;
    cs.partial = t;
    cs.partial_defaults = &t->defaults;
    const Type* mt = ResolveType(*d.type, cs);
    if (t->Find(d.name)) Fail(d.loc, "ST021", "'" + d.text + "' is declared twice");
    if (mt->kind == TK::kFb && (is_function || t->kind == TK::kStruct)) {
      Fail(d.type->loc, "ST026",
           std::string("a FUNCTION_BLOCK instance cannot be declared in a ") +
               (is_function ? "FUNCTION" : "STRUCT"));
    }
    const bool inout = d.section == Section::kInOut;
    const uint32_t size = inout ? 8 : mt->size;
    const uint32_t align = inout ? 8 : mt->align;
    Member m;
    m.name = d.name;
    m.text = d.text;
    m.type = mt;
    m.section = d.section;
    m.constant = d.constant;
    m.retain = d.retain;
    m.hidden = d.name.rfind("__", 0) == 0;
    m.loc = d.loc;
    m.offset = AlignUp(t->size, align);
    t->align = std::max(t->align, align);
    t->size = m.offset + size;
    t->defaults.resize(t->size);
    if (!inout) std::memcpy(t->defaults.data() + m.offset, mt->defaults.data(), mt->size);
    t->members.push_back(m);
    if (d.init) {
      if (inout) Fail(d.init->loc, "ST058", "a VAR_IN_OUT cannot have an initial value");
      ApplyInit(mt, *d.init, t->defaults, m.offset, cs);
    }
    if (d.constant && !IsElementary(mt->kind) && mt->kind != TK::kArray &&
        mt->kind != TK::kStruct) {
      Fail(d.loc, "ST027", "CONSTANT needs an elementary, array or struct type");
    }
  }
  void FinishComposite(Type* t) {
    t->size = AlignUp(t->size, t->align);
    t->defaults.resize(t->size);
    t->done = true;
  }

  void ApplyInit(const Type* t, const Init& in, std::vector<uint8_t>& buf, uint32_t off,
                 Scope& cs) {
    switch (in.kind) {
      case InitKind::kExpr: {
        if (!IsElementary(t->kind)) {
          Fail(in.loc, "ST058",
               "expected " +
                   std::string(t->kind == TK::kArray ? "an array initialiser [..]"
                                                     : "a structure initialiser (x := ..)") +
                   " for type " + t->name);
        }
        TExpr e = Coerce(CompileExpr(*in.expr, cs), t, in.loc);
        if (!e.is_const) Fail(in.loc, "ST053", "initial value must be a constant expression");
        StoreConst(e, buf.data() + off);
        return;
      }
      case InitKind::kArray: {
        if (t->kind != TK::kArray)
          Fail(in.loc, "ST058", "array initialiser for non-array type " + t->name);
        const uint32_t es = t->elem->size;
        const uint64_t total = es ? t->size / es : 0;
        uint64_t k = 0;
        for (const auto& [rep, value] : in.items) {
          int64_t n = rep ? ConstInt(*rep, cs) : 1;
          for (int64_t j = 0; j < n; ++j, ++k) {
            if (k >= total) {
              Fail(value->loc, "ST058", "too many initial values for " + t->name);
            }
            bool empty = value->kind == InitKind::kArray && value->items.empty() && !value->expr;
            if (!empty) ApplyInit(t->elem, *value, buf, off + static_cast<uint32_t>(k * es), cs);
          }
        }
        return;
      }
      case InitKind::kStruct: {
        if (t->kind != TK::kStruct && t->kind != TK::kFb) {
          Fail(in.loc, "ST058", "structure initialiser for type " + t->name);
        }
        for (size_t i = 0; i < in.fields.size(); ++i) {
          const Member* m = t->Find(in.fields[i].first);
          if (!m || m->hidden) {
            Fail(in.field_locs[i], "ST052",
                 "type " + t->name + " has no member '" + in.fields[i].first + "'");
          }
          if (m->section == Section::kInOut || m->section == Section::kTemp) {
            Fail(in.field_locs[i], "ST058", "'" + m->text + "' cannot be initialised here");
          }
          ApplyInit(m->type, *in.fields[i].second, buf, off + m->offset, cs);
        }
        return;
      }
    }
  }

  void StoreConst(const TExpr& e, uint8_t* dst) {
    Ctx c;
    WithScalar(e.type->kind, [&]<class T, class V>() {
      St<T>(dst, ToStore<T, V>(Ev<V>(*e.node, c)));
      return 0;
    });
  }

  int64_t ConstInt(const Expr& x, Scope& cs) {
    TExpr e = CompileExpr(x, cs);
    if (e.IsLit() && !e.lit_real) {
      if (e.ival < INT64_MIN || e.ival > INT64_MAX) Fail(x.loc, "ST056", "constant out of range");
      return static_cast<int64_t>(e.ival);
    }
    if (e.IsLit() || !IsIntLike(e.type->kind) || !e.is_const) {
      Fail(x.loc, "ST053", "expected a constant integer expression");
    }
    Ctx c;
    return e.node->I(c);
  }

  void LayoutGlobals() {
    for (const Unit& u : P.units) {
      for (const VarDecl& d : u.globals) {
        Guard([&] {
          Scope cs;
          cs.init_mode = true;
          const Type* t = ResolveType(*d.type, cs);
          for (const Member& g : P.globals) {
            if (g.name == d.name) Fail(d.loc, "ST021", "global '" + d.text + "' is declared twice");
          }
          if (pous_.count(d.name)) Fail(d.loc, "ST021", "'" + d.text + "' is already a POU name");
          Member m;
          m.name = d.name;
          m.text = d.text;
          m.type = t;
          m.section = Section::kGlobal;
          m.constant = d.constant;
          m.retain = d.retain;
          m.loc = d.loc;
          m.offset = AllocMem(t->size, t->align);
          std::memcpy(P.image.data() + m.offset, t->defaults.data(), t->size);
          if (d.init) ApplyInit(t, *d.init, P.image, m.offset, cs);
          P.globals.push_back(m);
        });
      }
    }
  }

  std::set<const Pou*> fb_in_progress_;
  Type* ResolveFb(const Pou& pou) {
    if (auto it = fb_types_.find(pou.name); it != fb_types_.end()) return it->second;
    if (!fb_in_progress_.insert(&pou).second) {
      Fail(pou.loc, "ST025", "FUNCTION_BLOCK '" + pou.text + "' contains an instance of itself");
    }
    Type* t = NewType();
    t->kind = TK::kFb;
    t->name = pou.text;
    t->is_program = pou.kind == PouKind::kProgram;
    for (const VarDecl& d : pou.vars) {
      try {
        AddDecl(t, d, false);
      } catch (const StError& e) {
        Report(e);
      }
    }
    FinishComposite(t);
    auto code = std::make_unique<FbCode>();
    code->type = t;
    for (const Member& m : t->members) {
      if (m.section != Section::kTemp) continue;
      auto& tv = code->temps;
      if (!tv.empty() && tv.back().first + tv.back().second == m.offset) {
        tv.back().second += m.type->size;  // adjacent temps: one memcpy
      } else {
        tv.emplace_back(m.offset, m.type->size);
      }
    }
    t->code = code.get();
    P.fb_codes.push_back(std::move(code));
    fb_in_progress_.erase(&pou);
    fb_types_[pou.name] = t;
    return t;
  }

  void LayoutFunction(const Pou& pou) {
    auto f = std::make_unique<FuncCode>();
    f->name = pou.name;
    f->text = pou.text;
    f->pou = &pou;
    Type* fr = NewType();
    fr->kind = TK::kStruct;
    fr->name = "frame of " + pou.text;
    f->frame = fr;
    Scope cs;
    cs.init_mode = true;
    for (const VarDecl& d : pou.vars) {
      if (d.section == Section::kInput || d.section == Section::kInOut) AddDecl(fr, d, true);
    }
    f->inputs_size = fr->size;
    for (const VarDecl& d : pou.vars) {
      if (d.section == Section::kOutput) AddDecl(fr, d, true);
    }
    if (pou.ret) {
      f->ret = ResolveType(*pou.ret, cs);
      if (!IsElementary(f->ret->kind)) {
        Fail(pou.ret->loc, "ST026", "a FUNCTION must return an elementary type (use VAR_OUTPUT)");
      }
      if (fr->Find(pou.name)) Fail(pou.loc, "ST021", "'" + pou.text + "' is declared twice");
      Member m;
      m.name = pou.name;
      m.text = pou.text;
      m.type = f->ret;
      m.section = Section::kOutput;
      m.offset = AlignUp(fr->size, f->ret->align);
      fr->align = std::max(fr->align, f->ret->align);
      fr->size = m.offset + f->ret->size;
      fr->defaults.resize(fr->size);
      fr->members.push_back(m);
    }
    for (const VarDecl& d : pou.vars) {
      if (d.section != Section::kInput && d.section != Section::kInOut &&
          d.section != Section::kOutput) {
        AddDecl(fr, d, true);
      }
    }
    FinishComposite(fr);
    f->frame_off = AllocMem(fr->size, fr->align);
    std::memcpy(P.image.data() + f->frame_off, fr->defaults.data(), fr->size);
    if (f->ret) f->ret_off = f->frame_off + fr->Find(pou.name)->offset;
    funcs_[pou.name] = f.get();
    P.funcs.push_back(std::move(f));
  }

  void CollectRetain(const Type* t, uint32_t base) {
    for (const Member& m : t->members) {
      if (m.section == Section::kInOut) continue;
      if (m.retain) {
        P.retain_ranges.emplace_back(base + m.offset, m.type->size);
      } else if (m.type->kind == TK::kFb) {
        CollectRetain(m.type, base + m.offset);
      }
    }
  }

  void CheckRecursion() {
    std::map<const FuncCode*, int> state;
    std::vector<const FuncCode*> stack;
    std::function<void(const FuncCode*)> dfs = [&](const FuncCode* f) {
      state[f] = 1;
      stack.push_back(f);
      for (const FuncCode* g : f->callees) {
        if (state[g] == 1) {
          std::string chain;
          auto it = std::find(stack.begin(), stack.end(), g);
          for (; it != stack.end(); ++it) chain += (*it)->text + " -> ";
          Report(StError{
              "ST045",
              "recursive call " + chain + g->text + " (IEC 61131-3 does not allow recursion)",
              g->pou->loc});
        } else if (state[g] == 0) {
          dfs(g);
        }
      }
      stack.pop_back();
      state[f] = 2;
    };
    for (const auto& f : P.funcs) {
      if (state[f.get()] == 0) dfs(f.get());
    }
  }

  // ---------------------------------------------------------------- statements
  Block CompileBlock(const StmtList& list, Scope& s) {
    Block b;
    for (const StmtPtr& st : list) {
      try {
        StmtUP n = CompileStmt(*st, s);
        if (n) {
          n->loc = AddLoc(st->loc);
          b.push_back(std::move(n));
        }
      } catch (const StError& e) {
        Report(e);
      }
    }
    return b;
  }

  TExpr CompileCond(const Expr& e, Scope& s, const char* what) {
    TExpr c = CompileExpr(e, s);
    if (c.IsLit() || c.type->kind != TK::kBool) {
      Fail(e.loc, "ST032", std::string(what) + " must be BOOL, found " + TypeName(c));
    }
    Materialize(c);
    return c;
  }

  StmtUP CompileStmt(const Stmt& st, Scope& s) {
    switch (st.kind) {
      case StmtKind::kEmpty:
        return nullptr;
      case StmtKind::kAssign: {
        TExpr lhs = CompileExpr(*st.a, s);
        if (!lhs.place) Fail(st.a->loc, "ST033", "left side of ':=' is not a variable");
        if (!lhs.place->writable) {
          Fail(st.a->loc, "ST033", "cannot assign to '" + lhs.place->name + "'");
        }
        const Type* saved = s.hint;
        s.hint = lhs.place->type;
        TExpr rhs = CompileExpr(*st.b, s);
        s.hint = saved;
        return MakeAssign(std::move(*lhs.place), std::move(rhs), st.b->loc);
      }
      case StmtKind::kCall:
        return CompileCallStmt(*st.a, s);
      case StmtKind::kIf: {
        // Compiled in source order (diagnostics), built back to front: ELSIF nests in ELSE.
        std::vector<std::pair<ExprUP, Block>> branches;
        for (const auto& [cond, body] : st.branches) {
          TExpr c = CompileCond(*cond, s, "IF condition");
          Block b = CompileBlock(body, s);
          branches.emplace_back(std::move(c.node), std::move(b));
        }
        Block tail = CompileBlock(st.else_body, s);
        for (size_t i = branches.size(); i-- > 1;) {
          StmtUP n =
              MakeIf(std::move(branches[i].first), std::move(branches[i].second), std::move(tail));
          n->loc = AddLoc(st.loc);
          tail = Block{};
          tail.push_back(std::move(n));
        }
        return MakeIf(std::move(branches[0].first), std::move(branches[0].second), std::move(tail));
      }
      case StmtKind::kCase:
        return CompileCase(st, s);
      case StmtKind::kFor:
        return CompileFor(st, s);
      case StmtKind::kWhile: {
        auto n = std::make_unique<WhileNode>();
        n->cond = CompileCond(*st.a, s, "WHILE condition").node;
        ++s.loops;
        n->body = CompileBlock(st.body, s);
        --s.loops;
        return n;
      }
      case StmtKind::kRepeat: {
        auto n = std::make_unique<RepeatNode>();
        ++s.loops;
        n->body = CompileBlock(st.body, s);
        --s.loops;
        n->cond = CompileCond(*st.a, s, "UNTIL condition").node;
        return n;
      }
      case StmtKind::kExit:
      case StmtKind::kContinue:
        if (s.loops == 0) {
          Fail(
              st.loc, "ST055",
              std::string(st.kind == StmtKind::kExit ? "EXIT" : "CONTINUE") + " outside of a loop");
        }
        return std::make_unique<JumpNode>(st.kind == StmtKind::kExit ? Flow::kExit
                                                                     : Flow::kContinue);
      case StmtKind::kReturn:
        return std::make_unique<JumpNode>(Flow::kReturn);
    }
    return nullptr;
  }

  StmtUP CompileCase(const Stmt& st, Scope& s) {
    TExpr sel = CompileExpr(*st.a, s);
    if (sel.IsLit() || !(IsIntLike(sel.type->kind) || sel.type->kind == TK::kEnum)) {
      Fail(st.a->loc, "ST034",
           "CASE selector must be an integer or enumeration, found " + TypeName(sel));
    }
    const Type* t = sel.type;
    Materialize(sel);
    auto n = std::make_unique<CaseNode>();
    n->sel = std::move(sel.node);
    n->u64 = IsU64(t->kind);
    for (const CaseItem& item : st.cases) {
      uint32_t idx = static_cast<uint32_t>(n->blocks.size());
      for (const CaseLabel& l : item.labels) {
        int64_t lo = CaseValue(*l.lo, t, s);
        int64_t hi = l.hi ? CaseValue(*l.hi, t, s) : lo;
        if (hi < lo) Fail(l.lo->loc, "ST054", "empty CASE range");
        for (const CaseNode::Range& r : n->ranges) {
          if (lo <= r.hi && hi >= r.lo)
            Fail(l.lo->loc, "ST054", "CASE label overlaps an earlier label");
        }
        n->ranges.push_back({lo, hi, idx});
      }
      n->blocks.push_back(CompileBlock(item.body, s));
    }
    n->otherwise = CompileBlock(st.else_body, s);
    return n;
  }
  int64_t CaseValue(const Expr& e, const Type* t, Scope& s) {
    TExpr v = Coerce(CompileExpr(e, s), t, e.loc);
    if (!v.is_const) Fail(e.loc, "ST053", "CASE label must be a constant");
    Ctx c;
    return v.node->I(c);
  }

  StmtUP CompileFor(const Stmt& st, Scope& s) {
    TExpr var = CompileExpr(*st.a, s);
    if (!var.place || var.place->base == kDynBase || !var.place->writable ||
        !IsInt(var.place->type->kind)) {
      Fail(st.a->loc, "ST060", "FOR control variable must be a plain integer variable");
    }
    const Type* t = var.place->type;
    ExprUP from = Coerce(CompileExpr(*st.b, s), t, st.b->loc).node;
    ExprUP to = Coerce(CompileExpr(*st.c, s), t, st.c->loc).node;
    ExprUP by = st.d ? Coerce(CompileExpr(*st.d, s), t, st.d->loc).node : nullptr;
    ++s.loops;
    Block body = CompileBlock(st.body, s);
    --s.loops;
    const int base = var.place->base;
    const uint32_t off = var.place->off;
    return WithInt(t->kind, [&]<class T>() -> StmtUP {
      auto make = [&]<int B>() -> StmtUP {
        auto n = std::make_unique<ForNode<T, B>>();
        n->off = off;
        n->from = std::move(from);
        n->to = std::move(to);
        n->by = std::move(by);
        n->body = std::move(body);
        n->loc = AddLoc(st.loc);
        return n;
      };
      if (base == kSelfBase) return make.template operator()<kSelfBase>();
      return make.template operator()<kMemBase>();
    });
  }

  StmtUP MakeAssign(Place&& p, TExpr&& rhs, const Loc& loc) {
    if (!IsElementary(p.type->kind)) {
      if (p.type->kind == TK::kFb)
        Fail(loc, "ST031", "function block instances cannot be assigned");
      if (!rhs.place || rhs.IsLit() || !SameType(rhs.type, p.type)) {
        Fail(loc, "ST031", "cannot assign " + TypeName(rhs) + " to " + p.type->name);
      }
      uint32_t size = p.type->size;
      return std::make_unique<CopyAgg>(MakeAddr(std::move(p)), MakeAddr(std::move(*rhs.place)),
                                       size);
    }
    ExprUP n = Coerce(std::move(rhs), p.type, loc).node;
    return MakeStore(std::move(p), std::move(n));
  }

  StmtUP MakeStore(Place&& p, ExprUP n) {
    if ((IsReal(p.type->kind) || p.type->kind == TK::kBool) && p.base != kDynBase) {
      if (StmtUP fused = n->FuseStore(p.base, p.off)) return fused;
    }
    return WithScalar(p.type->kind, [&]<class T, class V>() -> StmtUP {
      switch (p.base) {
        case kSelfBase:
          return std::make_unique<StoreOff<T, V, kSelfBase>>(p.off, std::move(n));
        case kMemBase:
          return std::make_unique<StoreOff<T, V, kMemBase>>(p.off, std::move(n));
        case kFbpBase:
          return std::make_unique<StoreOff<T, V, kFbpBase>>(p.off, std::move(n));
        default:
          return std::make_unique<StoreDyn<T, V>>(MakeAddr(std::move(p)), std::move(n));
      }
    });
  }
  ExprUP MakeLoad(Place&& p) {
    return WithScalar(p.type->kind, [&]<class T, class V>() -> ExprUP {
      switch (p.base) {
        case kSelfBase:
          return std::make_unique<LoadOff<T, V, kSelfBase>>(p.off);
        case kMemBase:
          return std::make_unique<LoadOff<T, V, kMemBase>>(p.off);
        case kFbpBase:
          return std::make_unique<LoadOff<T, V, kFbpBase>>(p.off);
        default:
          return std::make_unique<LoadDyn<T, V>>(MakeAddr(std::move(p)));
      }
    });
  }
  static AddrUP MakeAddr(Place&& p) {
    switch (p.base) {
      case kSelfBase:
        return std::make_unique<BaseAddr<kSelfBase>>(p.off);
      case kMemBase:
        return std::make_unique<BaseAddr<kMemBase>>(p.off);
      case kFbpBase:
        return std::make_unique<BaseAddr<kFbpBase>>(p.off);
      default:
        if (p.off == 0) return std::move(p.dyn);
        return std::make_unique<DynOffAddr>(std::move(p.dyn), p.off);
    }
  }

  // ---------------------------------------------------------------- types
  static bool SameType(const Type* a, const Type* b) {
    if (a == b) return true;
    if (a->kind != b->kind) return false;
    if (IsElementary(a->kind) && a->kind != TK::kEnum) return true;
    if (a->kind == TK::kEnum) return a->enumerators == b->enumerators && a->name == b->name;
    if (a->kind == TK::kArray) return a->dims == b->dims && SameType(a->elem, b->elem);
    return false;
  }

  /// IEC 61131-3 3rd ed. implicit (widening) conversions.
  static bool Widens(TK f, TK t) {
    if (f == t) return true;
    if (IsInt(f) && IsInt(t)) {
      if (BitWidth(t) <= BitWidth(f)) return false;
      return IsSignedInt(f) == IsSignedInt(t) || IsUnsignedInt(f);
    }
    if (IsInt(f) && t == TK::kReal) return BitWidth(f) <= 16;
    if (IsInt(f) && t == TK::kLReal) return BitWidth(f) <= 32;
    if (f == TK::kReal && t == TK::kLReal) return true;
    if (IsBits(f) && IsBits(t)) return BitWidth(t) > BitWidth(f);
    return false;
  }

  static std::string TypeName(const TExpr& e) {
    if (e.IsLit()) return e.lit_real ? "a real literal" : "an integer literal";
    return e.type->name;
  }

  const Type* ElemOfKind(TK k) const {
    for (const auto& [n, t] : types_) {
      if (t->kind == k && n == t->name) return t;
    }
    return lint_t_;
  }

  void Materialize(TExpr& e) {
    if (e.node) return;
    if (e.IsLit()) {
      e = Coerce(std::move(e), e.lit_real ? lreal_t_ : lint_t_, e.loc);
      return;
    }
    if (!e.place || !IsElementary(e.type->kind)) {
      std::string msg = "'";
      msg += e.place ? e.place->name : std::string("expression");
      msg += "' of type ";
      msg += e.type->name;
      msg += " is not an elementary value";
      Fail(e.loc, "ST031", msg);
    }
    e.node = MakeLoad(std::move(*e.place));
    e.place.reset();
  }

  void Fold(TExpr& r, const Loc& loc) {
    if (!r.is_const || !r.node) return;
    Ctx c;
    try {
      switch (EvalKind(r.type->kind)) {
        case 0:
          r.node = std::make_unique<Const<bool>>(r.node->B(c));
          break;
        case 1:
          r.node = std::make_unique<Const<int64_t>>(r.node->I(c));
          break;
        case 2:
          r.node = std::make_unique<Const<float>>(r.node->F(c));
          break;
        default:
          r.node = std::make_unique<Const<double>>(r.node->D(c));
          break;
      }
    } catch (const Fault& f) {
      Fail(loc, "ST057", "constant expression: " + f.message);
    }
  }

  TExpr Coerce(TExpr&& e, const Type* t, const Loc& loc) {
    if (!IsElementary(t->kind)) {
      Fail(loc, "ST031", "expected a value of type " + t->name);
    }
    TExpr r;
    r.type = t;
    r.loc = e.loc;
    r.has_call = e.has_call;
    const TK k = t->kind;
    if (e.IsLit()) {
      r.is_const = true;
      if (!e.lit_real) {
        if (IsIntLike(k) || (k == TK::kBool && (e.ival == 0 || e.ival == 1))) {
          if (e.ival < MinOf(k) || e.ival > MaxOf(k)) {
            Fail(e.loc, "ST056",
                 "integer literal " + I128Str(e.ival) + " out of range for " + t->name);
          }
          if (k == TK::kBool) {
            r.node = std::make_unique<Const<bool>>(e.ival != 0);
          } else {
            r.node = std::make_unique<Const<int64_t>>(
                static_cast<int64_t>(static_cast<uint64_t>(e.ival)));
            r.node = WithInt(k, [&]<class T>() -> ExprUP {
              return std::make_unique<Const<int64_t>>(Wrap<T>(static_cast<uint64_t>(e.ival)));
            });
          }
          return r;
        }
        if (k == TK::kReal) {
          r.node = std::make_unique<Const<float>>(static_cast<float>(e.ival));
          return r;
        }
        if (k == TK::kLReal) {
          r.node = std::make_unique<Const<double>>(static_cast<double>(e.ival));
          return r;
        }
        Fail(e.loc, "ST031", "cannot use an integer literal as " + t->name);
      }
      if (k == TK::kReal) {
        r.node = std::make_unique<Const<float>>(static_cast<float>(e.rval));
        return r;
      }
      if (k == TK::kLReal) {
        r.node = std::make_unique<Const<double>>(e.rval);
        return r;
      }
      Fail(e.loc, "ST031", "cannot implicitly convert a real literal to " + t->name);
    }
    Materialize(e);
    r.is_const = e.is_const;
    if (SameType(e.type, t)) {
      r.node = std::move(e.node);
      return r;
    }
    // Constants (e.g. MUX(k, 1.0, 2.0) or SQRT(2.0), typed LINT/LREAL from literals) narrow
    // implicitly when the value fits the target.
    if (e.is_const && IsIntLike(e.type->kind) && IsIntLike(k)) {
      Ctx c;
      int64_t v = e.node->I(c);
      I128 wide =
          IsU64(e.type->kind) ? static_cast<I128>(static_cast<uint64_t>(v)) : static_cast<I128>(v);
      if (wide >= MinOf(k) && wide <= MaxOf(k)) {
        r.node = std::make_unique<Const<int64_t>>(v);
        return r;
      }
    }
    if (e.is_const && e.type->kind == TK::kLReal && k == TK::kReal) {
      Ctx c;
      r.node = std::make_unique<Const<float>>(static_cast<float>(e.node->D(c)));
      return r;
    }
    if (e.type->kind != TK::kEnum && k != TK::kEnum && Widens(e.type->kind, k)) {
      r.node = MakeConv(std::move(e.node), e.type->kind, k);
      Fold(r, loc);
      return r;
    }
    std::string hint;
    if (e.type->kind != TK::kEnum && k != TK::kEnum) {
      hint = " (use " + e.type->name + "_TO_" + t->name + ")";
    }
    Fail(e.loc, "ST031", "cannot implicitly convert " + e.type->name + " to " + t->name + hint);
  }

  static ExprUP MakeConv(ExprUP a, TK from, TK to) {
    if (from == to) return a;
    if (from == TK::kBool) {
      if (IsIntLike(to)) return Cv<bool, int64_t, FnBToI>(std::move(a), from);
      if (to == TK::kReal) return Cv<bool, float, FnBToR<float>>(std::move(a), from);
      if (to == TK::kLReal) return Cv<bool, double, FnBToR<double>>(std::move(a), from);
      if (to == TK::kTime) return Cv<bool, int64_t, FnBToTime>(std::move(a), from);
      return nullptr;
    }
    if (IsIntLike(from) || from == TK::kEnum) {
      if (to == TK::kBool) return Cv<int64_t, bool, FnIToB>(std::move(a), from);
      if (IsIntLike(to)) {
        return WithInt(
            to, [&]<class T>() { return Cv<int64_t, int64_t, FnWrapI<T>>(std::move(a), from); });
      }
      const bool u = IsU64(from);
      if (to == TK::kReal) {
        return u ? Cv<int64_t, float, FnIToR<float, true>>(std::move(a), from)
                 : Cv<int64_t, float, FnIToR<float, false>>(std::move(a), from);
      }
      if (to == TK::kLReal) {
        return u ? Cv<int64_t, double, FnIToR<double, true>>(std::move(a), from)
                 : Cv<int64_t, double, FnIToR<double, false>>(std::move(a), from);
      }
      if (to == TK::kTime) return Cv<int64_t, int64_t, FnMsToTime>(std::move(a), from);
      return nullptr;
    }
    if (IsReal(from)) {
      return WithReal(from, [&]<class R>() -> ExprUP {
        if (to == TK::kBool) return Cv<R, bool, FnRToB<R>>(std::move(a), from);
        if (IsIntLike(to)) {
          return WithInt(
              to, [&]<class T>() { return Cv<R, int64_t, FnRToI<T, R>>(std::move(a), from); });
        }
        if (to == TK::kReal) return Cv<R, float, FnRToR<R, float>>(std::move(a), from);
        if (to == TK::kLReal) return Cv<R, double, FnRToR<R, double>>(std::move(a), from);
        if (to == TK::kTime) return Cv<R, int64_t, FnRToTime<R>>(std::move(a), from);
        return nullptr;
      });
    }
    if (from == TK::kTime) {
      if (to == TK::kBool) return Cv<int64_t, bool, FnIToB>(std::move(a), from);
      if (IsIntLike(to)) {
        return WithInt(
            to, [&]<class T>() { return Cv<int64_t, int64_t, FnTimeToMs<T>>(std::move(a), from); });
      }
      if (to == TK::kReal) return Cv<int64_t, float, FnTimeToR<float>>(std::move(a), from);
      if (to == TK::kLReal) return Cv<int64_t, double, FnTimeToR<double>>(std::move(a), from);
    }
    return nullptr;
  }

  const Type* Common(const TExpr& a, const TExpr& b, const std::string& op, const Loc& loc) {
    auto takes = [](const Type* t, const TExpr& lit) {
      TK k = t->kind;
      if (lit.lit_real) return IsReal(k);
      return IsIntLike(k) || IsReal(k);
    };
    if (a.IsLit() && !b.IsLit()) {
      if (takes(b.type, a)) return b.type;
    } else if (!a.IsLit() && b.IsLit()) {
      if (takes(a.type, b)) return a.type;
    } else if (!a.IsLit() && !b.IsLit()) {
      if (SameType(a.type, b.type)) return a.type;
      if (a.type->kind != TK::kEnum && b.type->kind != TK::kEnum) {
        if (Widens(a.type->kind, b.type->kind)) return b.type;
        if (Widens(b.type->kind, a.type->kind)) return a.type;
      }
    }
    Fail(loc, "ST030",
         "operands of '" + op + "' have incompatible types " + TypeName(a) + " and " + TypeName(b));
  }

  // ---------------------------------------------------------------- expressions
  TExpr ConstFromBytes(const Type* t, const uint8_t* p) {
    TExpr r;
    r.type = t;
    r.is_const = true;
    r.node = WithScalar(t->kind, [&]<class T, class V>() -> ExprUP {
      return std::make_unique<Const<V>>(ToEval<T, V>(Ld<T>(p)));
    });
    return r;
  }

  TExpr Lookup(const Expr& e, Scope& s) {
    const std::string& n = e.name;
    const std::string label = (e.hash ? "#" : "") + e.text;
    if (s.init_mode) {
      if (s.partial) {
        if (const Member* m = s.partial->Find(n)) {
          if (!m->constant || !IsElementary(m->type->kind)) {
            Fail(e.loc, "ST053",
                 "initial value must be constant: '" + label + "' is not a CONSTANT");
          }
          TExpr r = ConstFromBytes(m->type, s.partial_defaults->data() + m->offset);
          r.loc = e.loc;
          return r;
        }
      }
      if (!e.hash) {
        for (const Member& g : P.globals) {
          if (g.name != n) continue;
          if (!g.constant || !IsElementary(g.type->kind)) {
            Fail(e.loc, "ST053",
                 "initial value must be constant: '" + label + "' is not a CONSTANT");
          }
          TExpr r = ConstFromBytes(g.type, P.image.data() + g.offset);
          r.loc = e.loc;
          return r;
        }
        if (auto r = Enumerator(e)) return std::move(*r);
      }
      Fail(e.loc, "ST020", "undeclared identifier '" + label + "'");
    }
    const Member* m = nullptr;
    int base = kSelfBase;
    uint32_t off = 0;
    const std::vector<uint8_t>* defs = nullptr;
    uint32_t def_off = 0;
    if (s.func) {
      m = s.func->frame->Find(n);
      base = kMemBase;
      if (m) {
        off = s.func->frame_off + m->offset;
        defs = &s.func->frame->defaults;
        def_off = m->offset;
      }
    } else if (s.self) {
      m = s.self->Find(n);
      if (m) {
        off = m->offset;
        defs = &s.self->defaults;
        def_off = m->offset;
      }
    }
    if (!m && !e.hash) {
      for (const Member& g : P.globals) {
        if (g.name == n) {
          m = &g;
          base = kMemBase;
          off = g.offset;
          defs = &P.image;
          def_off = g.offset;
          break;
        }
      }
    }
    if (!m) {
      if (!e.hash) {
        if (auto r = Enumerator(e)) return std::move(*r);
      }
      if (e.hash) Fail(e.loc, "ST020", "'" + label + "' is not a local variable");
      if (funcs_.count(n)) Fail(e.loc, "ST020", "function '" + e.text + "' used without '( )'");
      Fail(e.loc, "ST020", "undeclared identifier '" + label + "'");
    }
    TExpr r;
    r.type = m->type;
    r.loc = e.loc;
    Place p;
    p.type = m->type;
    p.base = base;
    p.off = off;
    p.name = m->text;
    p.writable = !m->constant;
    if (m->section == Section::kInOut) {
      p.dyn = std::make_unique<PtrAddr>(base == kSelfBase
                                            ? AddrUP(std::make_unique<BaseAddr<kSelfBase>>(off))
                                            : AddrUP(std::make_unique<BaseAddr<kMemBase>>(off)));
      p.base = kDynBase;
      p.off = 0;
    }
    if (m->constant && IsElementary(m->type->kind)) {
      r = ConstFromBytes(m->type, defs->data() + def_off);
      r.loc = e.loc;
    }
    r.place = std::move(p);
    return r;
  }

  std::optional<TExpr> Enumerator(const Expr& e) {
    auto it = enumerators_.find(e.name);
    if (it == enumerators_.end()) return std::nullopt;
    if (it->second.size() > 1) {
      Fail(e.loc, "ST028",
           "enumerator '" + e.text + "' is ambiguous (qualify it as Type#" + e.text + ")");
    }
    TExpr r;
    r.type = it->second[0].first;
    r.is_const = true;
    r.loc = e.loc;
    r.node = std::make_unique<Const<int64_t>>(it->second[0].second);
    return r;
  }

  TExpr CompileWithHint(const Expr& e, Scope& s, const Type* hint) {
    const Type* saved = s.hint;
    s.hint = hint;
    TExpr r = CompileExpr(e, s);
    s.hint = saved;
    return r;
  }

  TExpr CompileExpr(const Expr& e, Scope& s) {
    TExpr r = CompileExprInner(e, s);
    r.loc = e.loc;
    return r;
  }

  TExpr CompileExprInner(const Expr& e, Scope& s) {
    switch (e.kind) {
      case ExprKind::kIntLit:
      case ExprKind::kRealLit: {
        TExpr r;
        r.loc = e.loc;
        r.is_const = true;
        if (e.kind == ExprKind::kIntLit) {
          r.ival = e.op == "-" ? -static_cast<I128>(e.ival) : static_cast<I128>(e.ival);
        } else {
          r.lit_real = true;
          r.rval = e.op == "-" ? -e.rval : e.rval;
        }
        if (e.prefix.empty()) return r;
        const Type* t = FindElem(e.prefix);
        if (!t || t->kind == TK::kTime)
          Fail(e.loc, "ST003", "unknown literal type prefix '" + e.prefix + "#'");
        if (t->kind == TK::kBool && (r.lit_real || r.ival < 0 || r.ival > 1)) {
          Fail(e.loc, "ST056", "BOOL# literal must be 0 or 1");
        }
        return Coerce(std::move(r), t, e.loc);
      }
      case ExprKind::kBoolLit: {
        TExpr r;
        r.type = bool_t_;
        r.is_const = true;
        r.node = std::make_unique<Const<bool>>(e.ival != 0);
        return r;
      }
      case ExprKind::kTimeLit: {
        TExpr r;
        r.type = time_t_;
        r.is_const = true;
        r.node = std::make_unique<Const<int64_t>>(e.time_ns);
        return r;
      }
      case ExprKind::kEnumLit: {
        const Type* t = nullptr;
        if (auto it = type_decls_.find(e.prefix); it != type_decls_.end())
          t = ResolveTypeDecl(*it->second);
        if (!t || t->kind != TK::kEnum)
          Fail(e.loc, "ST022", "'" + e.prefix + "' is not an enumeration type");
        for (const auto& [name, v] : t->enumerators) {
          std::string up = name;
          for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
          if (up == e.name) {
            TExpr r;
            r.type = t;
            r.is_const = true;
            r.node = std::make_unique<Const<int64_t>>(v);
            return r;
          }
        }
        Fail(e.loc, "ST020", "enumeration " + t->name + " has no value '" + e.text + "'");
      }
      case ExprKind::kName:
        return Lookup(e, s);
      case ExprKind::kMember:
        return CompileMember(e, s);
      case ExprKind::kIndex:
        return CompileIndex(e, s);
      case ExprKind::kUnary:
        return CompileUnary(e, s);
      case ExprKind::kBinary:
        return CompileBinary(e, s);
      case ExprKind::kCall:
        return CompileCallExpr(e, s);
    }
    Fail(e.loc, "ST010", "bad expression");
  }

  TExpr CompileMember(const Expr& e, Scope& s) {
    TExpr b = CompileExpr(*e.kids[0], s);
    if (b.IsLit() || !b.place || (b.type->kind != TK::kStruct && b.type->kind != TK::kFb)) {
      Fail(e.loc, "ST052", "'" + e.text + "': " + TypeName(b) + " has no members");
    }
    const Type* t = b.type;
    const Member* m = t->Find(e.name);
    if (!m || m->hidden) Fail(e.loc, "ST052", t->name + " has no member '" + e.text + "'");
    Place p = std::move(*b.place);
    bool writable = p.writable;
    if (t->kind == TK::kFb && s.self != t) {
      if (m->section == Section::kOutput) {
        writable = false;
      } else if (m->section != Section::kInput) {
        Fail(e.loc, "ST033",
             "'" + m->text + "' is internal to " + t->name +
                 " (only VAR_INPUT and VAR_OUTPUT are accessible)");
      }
    }
    p.name += "." + m->text;
    p.type = m->type;
    p.off += m->offset;
    p.writable = writable && !m->constant;
    if (m->section == Section::kInOut) {
      p.dyn = std::make_unique<PtrAddr>(MakeAddr(std::move(p)));
      p.base = kDynBase;
      p.off = 0;
    }
    TExpr r;
    r.type = m->type;
    r.has_call = b.has_call;
    if (m->constant && IsElementary(m->type->kind)) {
      r = ConstFromBytes(m->type, t->defaults.data() + m->offset);
    }
    r.place = std::move(p);
    return r;
  }

  TExpr CompileIndex(const Expr& e, Scope& s) {
    TExpr b = CompileExpr(*e.kids[0], s);
    if (b.IsLit() || !b.place || b.type->kind != TK::kArray) {
      Fail(e.loc, "ST050", "indexed value is not an array (" + TypeName(b) + ")");
    }
    const Type* t = b.type;
    const size_t n = e.kids.size() - 1;
    if (n != t->dims.size()) {
      Fail(e.loc, "ST050",
           t->name + " needs " + std::to_string(t->dims.size()) + " index(es), got " +
               std::to_string(n));
    }
    Place p = std::move(*b.place);
    bool all_const = true;
    std::vector<TExpr> idx;
    bool has_call = b.has_call;
    for (size_t i = 0; i < n; ++i) {
      TExpr x = CompileExpr(*e.kids[i + 1], s);
      if (!x.IsLit() && !IsIntLike(x.type->kind)) {
        Fail(e.kids[i + 1]->loc, "ST050", "array index must be an integer, found " + TypeName(x));
      }
      if (x.IsLit() && x.lit_real)
        Fail(e.kids[i + 1]->loc, "ST050", "array index must be an integer");
      if (x.IsLit()) x = Coerce(std::move(x), lint_t_, x.loc);
      Materialize(x);
      all_const &= x.is_const;
      has_call |= x.has_call;
      idx.push_back(std::move(x));
    }
    p.name += "[..]";
    p.type = t->elem;
    if (all_const) {
      Ctx c;
      uint32_t add = 0;
      for (size_t i = 0; i < n; ++i) {
        int64_t v = idx[i].node->I(c);
        if (v < t->dims[i].first || v > t->dims[i].second) {
          Fail(e.kids[i + 1]->loc, "ST051",
               "index " + std::to_string(v) + " out of range [" + std::to_string(t->dims[i].first) +
                   ".." + std::to_string(t->dims[i].second) + "]");
        }
        add += static_cast<uint32_t>(v - t->dims[i].first) * t->strides[i];
      }
      p.off += add;
    } else {
      auto ia = std::make_unique<IndexAddr>();
      ia->base = MakeAddr(std::move(p));
      ia->loc = AddLoc(e.loc);
      for (size_t i = 0; i < n; ++i) {
        ia->dims.push_back(
            {std::move(idx[i].node), t->dims[i].first, t->dims[i].second, t->strides[i]});
      }
      p.dyn = std::move(ia);
      p.base = kDynBase;
      p.off = 0;
    }
    TExpr r;
    r.type = t->elem;
    r.has_call = has_call;
    r.place = std::move(p);
    return r;
  }

  TExpr CompileUnary(const Expr& e, Scope& s) {
    TExpr a = CompileExpr(*e.kids[0], s);
    if (e.op == "+") return a;
    if (a.IsLit()) {
      if (e.op == "-") {
        a.ival = -a.ival;
        a.rval = -a.rval;
        return a;
      }
      Fail(e.loc, "ST034", "NOT needs a typed operand (e.g. WORD#16#FF)");
    }
    if (!IsElementary(a.type->kind))
      Fail(e.loc, "ST034", "operator '" + e.op + "' not defined for " + a.type->name);
    Materialize(a);
    const TK k = a.type->kind;
    TExpr r;
    r.type = a.type;
    r.is_const = a.is_const;
    r.has_call = a.has_call;
    if (e.op == "-") {
      if (IsInt(k) || k == TK::kTime) {
        r.node = WithInt(
            k, [&]<class T>() -> ExprUP { return std::make_unique<NegI<T>>(std::move(a.node)); });
      } else if (IsReal(k)) {
        r.node = WithReal(
            k, [&]<class R>() -> ExprUP { return std::make_unique<NegR<R>>(std::move(a.node)); });
      } else {
        Fail(e.loc, "ST034", "unary '-' not defined for " + a.type->name);
      }
    } else {  // NOT
      if (k == TK::kBool) {
        r.node = std::make_unique<NotB>(std::move(a.node));
      } else if (IsIntLike(k)) {
        r.node = WithInt(
            k, [&]<class T>() -> ExprUP { return std::make_unique<NotI<T>>(std::move(a.node)); });
      } else {
        Fail(e.loc, "ST034", "NOT not defined for " + a.type->name);
      }
    }
    Fold(r, e.loc);
    return r;
  }

  TExpr FoldLits(const std::string& op, const TExpr& a, const TExpr& b, const Loc& loc) {
    TExpr r;
    r.is_const = true;
    r.loc = loc;
    // A comparison of two literals folds to a BOOL constant; nullopt for other operators.
    const auto fold_cmp = [&](auto x, auto y) -> std::optional<TExpr> {
      bool v;
      if (op == "=")
        v = x == y;
      else if (op == "<>")
        v = x != y;
      else if (op == "<")
        v = x < y;
      else if (op == ">")
        v = x > y;
      else if (op == "<=")
        v = x <= y;
      else if (op == ">=")
        v = x >= y;
      else
        return std::nullopt;
      TExpr c;
      c.type = bool_t_;
      c.is_const = true;
      c.node = std::make_unique<Const<bool>>(v);
      return c;
    };
    if (a.lit_real || b.lit_real) {
      double x = a.lit_real ? a.rval : static_cast<double>(a.ival);
      double y = b.lit_real ? b.rval : static_cast<double>(b.ival);
      if (auto c = fold_cmp(x, y)) return std::move(*c);
      r.lit_real = true;
      if (op == "+")
        r.rval = x + y;
      else if (op == "-")
        r.rval = x - y;
      else if (op == "*")
        r.rval = x * y;
      else if (op == "/")
        r.rval = x / y;
      else if (op == "**")
        r.rval = std::pow(x, y);
      else
        Fail(loc, "ST034", "operator '" + op + "' not defined for real literals");
      return r;
    }
    const I128 x = a.ival, y = b.ival;
    if (auto c = fold_cmp(x, y)) return std::move(*c);
    const I128 lim = static_cast<I128>(1) << 64;
    if (op == "+")
      r.ival = x + y;
    else if (op == "-")
      r.ival = x - y;
    else if (op == "*") {
      if (x != 0 && (y > lim || y < -lim || x > lim || x < -lim))
        Fail(loc, "ST056", "constant too large");
      r.ival = x * y;
    } else if (op == "/" || op == "MOD") {
      if (y == 0) Fail(loc, "ST057", "constant expression: division by zero");
      r.ival = op == "/" ? x / y : x % y;
    } else if (op == "**") {
      if (y < 0) {
        if (x == 0) Fail(loc, "ST057", "constant expression: division by zero");
        r.ival = x == 1 ? 1 : x == -1 ? ((y & 1) ? -1 : 1) : 0;
      } else {
        I128 v = 1;
        for (I128 i = 0; i < y; ++i) {
          v *= x;
          if (v > lim || v < -lim) Fail(loc, "ST056", "constant too large");
        }
        r.ival = v;
      }
    } else if (op == "AND")
      r.ival = x & y;
    else if (op == "OR")
      r.ival = x | y;
    else if (op == "XOR")
      r.ival = x ^ y;
    if (r.ival >= lim || r.ival <= -lim) Fail(loc, "ST056", "constant too large");
    return r;
  }

  TExpr CompileBinary(const Expr& e, Scope& s) {
    TExpr a = CompileExpr(*e.kids[0], s);
    TExpr b = CompileExpr(*e.kids[1], s);
    const std::string& op = e.op;
    if (a.IsLit() && b.IsLit()) return FoldLits(op, a, b, e.loc);
    for (const TExpr* x : {&a, &b}) {
      if (!x->IsLit() && !IsElementary(x->type->kind)) {
        Fail(x->loc, "ST034", "operator '" + op + "' not defined for " + x->type->name);
      }
    }
    if (op == "**") return CompilePow(std::move(a), std::move(b), e.loc);
    const bool cmp = op == "=" || op == "<>" || op == "<" || op == ">" || op == "<=" || op == ">=";
    const bool logic = op == "AND" || op == "OR" || op == "XOR";
    const bool is_time =
        (!a.IsLit() && a.type->kind == TK::kTime) || (!b.IsLit() && b.type->kind == TK::kTime);
    if (!cmp && !logic && is_time) return CompileTimeArith(op, std::move(a), std::move(b), e.loc);
    const Type* t = Common(a, b, op, e.loc);
    TExpr x = Coerce(std::move(a), t, e.loc);
    TExpr y = Coerce(std::move(b), t, e.loc);
    TExpr r;
    r.is_const = x.is_const && y.is_const;
    r.has_call = x.has_call || y.has_call;
    const TK k = t->kind;
    if (cmp) {
      r.type = bool_t_;
      COp o = op == "="    ? COp::kEq
              : op == "<>" ? COp::kNe
              : op == "<"  ? COp::kLt
              : op == ">"  ? COp::kGt
              : op == "<=" ? COp::kLe
                           : COp::kGe;
      switch (EvalKind(k)) {
        case 0:
          r.node = MakeCmpV<bool, false>(o, std::move(x.node), std::move(y.node));
          break;
        case 1:
          r.node = IsU64(k) ? MakeCmpV<int64_t, true>(o, std::move(x.node), std::move(y.node))
                            : MakeCmpV<int64_t, false>(o, std::move(x.node), std::move(y.node));
          break;
        case 2:
          r.node = MakeCmpRV<float>(o, std::move(x.node), std::move(y.node));
          break;
        default:
          r.node = MakeCmpRV<double>(o, std::move(x.node), std::move(y.node));
          break;
      }
    } else if (logic) {
      r.type = t;
      if (k == TK::kBool) {
        if (op == "AND")
          r.node = MakeBoolBin<BOp::kAnd>(std::move(x.node), std::move(y.node));
        else if (op == "OR")
          r.node = MakeBoolBin<BOp::kOr>(std::move(x.node), std::move(y.node));
        else
          r.node = MakeBoolBin<BOp::kXor>(std::move(x.node), std::move(y.node));
      } else if (IsIntLike(k)) {
        r.node = WithInt(k, [&]<class T>() -> ExprUP {
          if (op == "AND")
            return std::make_unique<IntBin<T, IOp::kAnd>>(std::move(x.node), std::move(y.node));
          if (op == "OR")
            return std::make_unique<IntBin<T, IOp::kOr>>(std::move(x.node), std::move(y.node));
          return std::make_unique<IntBin<T, IOp::kXor>>(std::move(x.node), std::move(y.node));
        });
      } else {
        Fail(e.loc, "ST034", "operator '" + op + "' not defined for " + t->name);
      }
    } else {
      r.type = t;
      if (IsInt(k)) {
        r.node = WithInt(k, [&]<class T>() -> ExprUP {
          ExprUP p = std::move(x.node), q = std::move(y.node);
          if (op == "+") return std::make_unique<IntBin<T, IOp::kAdd>>(std::move(p), std::move(q));
          if (op == "-") return std::make_unique<IntBin<T, IOp::kSub>>(std::move(p), std::move(q));
          if (op == "*") return std::make_unique<IntBin<T, IOp::kMul>>(std::move(p), std::move(q));
          if (op == "/") return std::make_unique<IntBin<T, IOp::kDiv>>(std::move(p), std::move(q));
          return std::make_unique<IntBin<T, IOp::kMod>>(std::move(p), std::move(q));
        });
      } else if (IsReal(k) && op != "MOD") {
        r.node = WithReal(k, [&]<class R>() -> ExprUP {
          ExprUP p = std::move(x.node), q = std::move(y.node);
          if (op == "+") return MakeRealBin<R, ROp::kAdd>(std::move(p), std::move(q));
          if (op == "-") return MakeRealBin<R, ROp::kSub>(std::move(p), std::move(q));
          if (op == "*") return MakeRealBin<R, ROp::kMul>(std::move(p), std::move(q));
          return MakeRealBin<R, ROp::kDiv>(std::move(p), std::move(q));
        });
      } else {
        Fail(e.loc, "ST034", "operator '" + op + "' not defined for " + t->name);
      }
    }
    r.node->loc = AddLoc(e.loc);
    Fold(r, e.loc);
    return r;
  }

  TExpr CompilePow(TExpr a, TExpr b, const Loc& loc) {
    const Type* bt;
    if (!a.IsLit()) {
      bt = a.type;
    } else if (!b.IsLit() && IsReal(b.type->kind)) {
      bt = b.type;
    } else if (a.lit_real) {
      bt = lreal_t_;
    } else {
      bt = IsInt(b.type->kind) ? b.type : lreal_t_;
    }
    TExpr r;
    r.type = bt;
    r.has_call = a.has_call || b.has_call;
    if (IsReal(bt->kind)) {
      TExpr x = Coerce(std::move(a), bt, loc);
      TExpr y;
      if (b.IsLit()) {
        y = Coerce(std::move(b), bt, loc);
      } else {
        if (!IsInt(b.type->kind) && !IsReal(b.type->kind))
          Fail(loc, "ST034", "exponent must be a number");
        Materialize(b);
        y.is_const = b.is_const;
        y.node = MakeConv(std::move(b.node), b.type->kind, bt->kind);
      }
      r.is_const = x.is_const && y.is_const;
      r.node = WithReal(bt->kind, [&]<class R>() -> ExprUP {
        return MakeRealBin<R, ROp::kPow>(std::move(x.node), std::move(y.node));
      });
    } else if (IsInt(bt->kind)) {
      TExpr x = Coerce(std::move(a), bt, loc);
      if (b.IsLit()) {
        if (b.lit_real) Fail(loc, "ST034", "integer ** REAL: convert the base to REAL first");
        b = Coerce(std::move(b), lint_t_, loc);
      } else if (!IsInt(b.type->kind)) {
        Fail(loc, "ST034", "integer ** " + b.type->name + ": convert the base to REAL first");
      }
      Materialize(b);
      r.is_const = x.is_const && b.is_const;
      r.node = WithInt(bt->kind, [&]<class T>() -> ExprUP {
        return std::make_unique<IntBin<T, IOp::kPow>>(std::move(x.node), std::move(b.node));
      });
    } else {
      Fail(loc, "ST034", "operator '**' not defined for " + bt->name);
    }
    r.node->loc = AddLoc(loc);
    Fold(r, loc);
    return r;
  }

  TExpr CompileTimeArith(const std::string& op, TExpr a, TExpr b, const Loc& loc) {
    TExpr r;
    r.type = time_t_;
    r.has_call = a.has_call || b.has_call;
    auto is_time = [](const TExpr& x) { return !x.IsLit() && x.type->kind == TK::kTime; };
    if (op == "+" || op == "-") {
      if (!is_time(a) || !is_time(b)) {
        Fail(loc, "ST030",
             "operands of '" + op + "' have incompatible types " + TypeName(a) + " and " +
                 TypeName(b));
      }
      Materialize(a);
      Materialize(b);
      r.is_const = a.is_const && b.is_const;
      if (op == "+")
        r.node = std::make_unique<IntBin<int64_t, IOp::kAdd>>(std::move(a.node), std::move(b.node));
      else
        r.node = std::make_unique<IntBin<int64_t, IOp::kSub>>(std::move(a.node), std::move(b.node));
    } else if (op == "*" || op == "/") {
      if (!is_time(a)) {
        if (op == "/") Fail(loc, "ST034", "only TIME / number is defined");
        std::swap(a, b);
      }
      if (is_time(b)) Fail(loc, "ST034", "TIME " + op + " TIME is not defined");
      Materialize(a);
      if ((b.IsLit() && !b.lit_real) || (!b.IsLit() && IsInt(b.type->kind))) {
        if (b.IsLit()) b = Coerce(std::move(b), lint_t_, loc);
        Materialize(b);
        r.is_const = a.is_const && b.is_const;
        if (op == "*")
          r.node =
              std::make_unique<IntBin<int64_t, IOp::kMul>>(std::move(a.node), std::move(b.node));
        else
          r.node =
              std::make_unique<IntBin<int64_t, IOp::kDiv>>(std::move(a.node), std::move(b.node));
      } else if (b.IsLit() || IsReal(b.type->kind)) {
        TExpr y = b.IsLit() ? Coerce(std::move(b), lreal_t_, loc) : std::move(b);
        Materialize(y);
        if (y.type->kind == TK::kReal) y.node = MakeConv(std::move(y.node), TK::kReal, TK::kLReal);
        r.is_const = a.is_const && y.is_const;
        if (op == "*")
          r.node = std::make_unique<TimeScale<false>>(std::move(a.node), std::move(y.node));
        else
          r.node = std::make_unique<TimeScale<true>>(std::move(a.node), std::move(y.node));
      } else {
        Fail(loc, "ST034", "TIME " + op + " " + b.type->name + " is not defined");
      }
    } else {
      Fail(loc, "ST034", "operator '" + op + "' not defined for TIME");
    }
    r.node->loc = AddLoc(loc);
    Fold(r, loc);
    return r;
  }

  // ---------------------------------------------------------------- calls
  // A name followed by '(' calls a variable only if it is an FB instance and no function of
  // that name exists (inside FUNCTION F, "F(...)" is a (recursive) call, not the result variable).
  bool IsVariable(const std::string& n, Scope& s) {
    const Member* m = nullptr;
    if (s.func) m = s.func->frame->Find(n);
    if (!m && s.self) m = s.self->Find(n);
    if (!m) {
      for (const Member& g : P.globals) {
        if (g.name == n) m = &g;
      }
    }
    if (!m) return false;
    return m->type->kind == TK::kFb || !funcs_.count(n);
  }

  StmtUP CompileCallStmt(const Expr& call, Scope& s) {
    const Expr& callee = *call.kids[0];
    if (callee.kind == ExprKind::kName && !callee.hash && !IsVariable(callee.name, s)) {
      if (auto it = funcs_.find(callee.name); it != funcs_.end()) {
        return CompileUserCall(it->second, call, s, true).stmt;
      }
      TExpr v = CompileBuiltin(callee, call, s);
      Materialize(v);
      auto st = std::make_unique<EvalStmt>();
      st->kind = EvalKind(v.type->kind);
      st->e = std::move(v.node);
      return st;
    }
    TExpr inst = CompileExpr(callee, s);
    if (inst.IsLit() || !inst.place || inst.type->kind != TK::kFb) {
      Fail(callee.loc, "ST040",
           "'" + callee.text + "' is not a function or function block instance");
    }
    const Type* ft = inst.type;
    if (ft->is_program) Fail(callee.loc, "ST040", "a PROGRAM cannot be called");
    auto n = std::make_unique<FbCallNode>();
    n->code = ft->code;
    std::set<std::string> bound;
    for (const Arg& a : call.args) {
      if (a.name.empty()) {
        Fail(a.loc, "ST046", "function block calls need formal arguments (name := value)");
      }
      const Member* m = ft->Find(a.name);
      if (!m || m->hidden) Fail(a.loc, "ST042", ft->name + " has no parameter '" + a.text + "'");
      if (!bound.insert(a.name).second)
        Fail(a.loc, "ST042", "parameter '" + a.text + "' given twice");
      if (!a.output) {
        if (m->section == Section::kInput) {
          Place tgt;
          tgt.type = m->type;
          tgt.base = kFbpBase;
          tgt.off = m->offset;
          TExpr v = CompileWithHint(*a.value, s, m->type);
          if (IsElementary(m->type->kind)) {
            TExpr cv = Coerce(std::move(v), m->type, a.value->loc);
            if (cv.is_const) {
              FbCallNode::ConstInput k{m->offset, m->type->size, 0};
              StoreConst(cv, reinterpret_cast<uint8_t*>(&k.bits));
              n->consts.push_back(k);
            } else {
              n->inputs.push_back(MakeStore(std::move(tgt), std::move(cv.node)));
            }
          } else {
            n->inputs.push_back(MakeAssign(std::move(tgt), std::move(v), a.value->loc));
          }
        } else if (m->section == Section::kInOut) {
          n->inputs.push_back(BindInOut(*m, kFbpBase, m->offset, *a.value, s));
        } else {
          Fail(a.loc, "ST042",
               "'" + a.text + "' is not an input of " + ft->name +
                   (m->section == Section::kOutput ? " (use '=>' for outputs)" : ""));
        }
      } else {
        if (m->section != Section::kOutput)
          Fail(a.loc, "ST042", "'" + a.text + "' is not an output of " + ft->name);
        n->outputs.push_back(BindOutput(*m, kFbpBase, m->offset, a, s));
      }
    }
    for (const Member& m : ft->members) {
      if (m.section == Section::kInOut && !bound.count(m.name)) {
        Fail(call.loc, "ST044", "VAR_IN_OUT '" + m.text + "' of " + ft->name + " must be assigned");
      }
    }
    n->PackConsts(ft->size);
    n->inst = MakeAddr(std::move(*inst.place));
    return n;
  }

  StmtUP BindInOut(const Member& m, int base, uint32_t off, const Expr& value, Scope& s) {
    TExpr v = CompileExpr(value, s);
    if (v.IsLit() || !v.place || !v.place->writable || !SameType(v.type, m.type)) {
      Fail(value.loc, "ST043",
           "VAR_IN_OUT '" + m.text + "' needs a writable variable of type " + m.type->name);
    }
    Place slot;
    slot.type = m.type;
    slot.base = base;
    slot.off = off;
    return std::make_unique<StorePtr>(MakeAddr(std::move(slot)), MakeAddr(std::move(*v.place)));
  }

  StmtUP BindOutput(const Member& m, int base, uint32_t off, const Arg& a, Scope& s) {
    TExpr target = CompileExpr(*a.value, s);
    if (target.IsLit() || !target.place || !target.place->writable) {
      Fail(a.value->loc, "ST033", "output '" + a.text + "' needs a writable variable after '=>'");
    }
    Place src;
    src.type = m.type;
    src.base = base;
    src.off = off;
    TExpr v;
    v.type = m.type;
    v.place = std::move(src);
    if (a.negate) {
      if (m.type->kind != TK::kBool) Fail(a.loc, "ST034", "NOT => needs a BOOL output");
      Materialize(v);
      v.node = std::make_unique<NotB>(std::move(v.node));
    }
    return MakeAssign(std::move(*target.place), std::move(v), a.value->loc);
  }

  struct CallResult {
    TExpr value;
    StmtUP stmt;
  };

  CallResult CompileUserCall(FuncCode* f, const Expr& call, Scope& s, bool as_stmt) {
    const Type* fr = f->frame;
    std::vector<const Member*> positional;
    for (const Member& m : fr->members) {
      if (m.section == Section::kInput || m.section == Section::kInOut) positional.push_back(&m);
    }
    struct Bound {
      const Member* m;
      const Arg* a;
    };
    std::vector<Bound> args;
    std::set<const Member*> seen;
    size_t pos = 0;
    bool has_call = false;
    for (const Arg& a : call.args) {
      const Member* m = nullptr;
      if (a.name.empty()) {
        if (pos >= positional.size()) {
          Fail(a.loc, "ST041",
               "too many arguments for " + f->text + " (expects " +
                   std::to_string(positional.size()) + ")");
        }
        m = positional[pos++];
      } else {
        m = fr->Find(a.name);
        if (!m ||
            (m->section != Section::kInput && m->section != Section::kInOut &&
             m->section != Section::kOutput) ||
            m->name == f->name) {
          Fail(a.loc, "ST042", f->text + " has no parameter '" + a.text + "'");
        }
        if (a.output != (m->section == Section::kOutput)) {
          Fail(a.loc, "ST042",
               "'" + a.text + "' is " + (a.output ? "not an output" : "an output (use '=>')") +
                   " of " + f->text);
        }
      }
      if (!seen.insert(m).second) Fail(a.loc, "ST042", "parameter '" + m->text + "' given twice");
      args.push_back({m, &a});
    }
    for (const Member* m : positional) {
      if (m->section == Section::kInOut && !seen.count(m)) {
        Fail(call.loc, "ST044", "VAR_IN_OUT '" + m->text + "' of " + f->text + " must be assigned");
      }
    }
    // First pass to learn whether any argument calls a function (then use scratch).
    std::vector<TExpr> values;
    for (const Bound& b : args) {
      if (b.m->section == Section::kInput) {
        values.push_back(CompileWithHint(*b.a->value, s, b.m->type));
        has_call |= values.back().has_call;
      } else {
        values.emplace_back();
      }
    }
    FuncInvoke inv;
    inv.f = f;
    inv.via_scratch = has_call;
    uint32_t base_off = f->frame_off;
    if (has_call) {
      inv.scratch_off = AllocMem(std::max<uint32_t>(f->inputs_size, 1), 8);
      base_off = inv.scratch_off;
    }
    for (size_t i = 0; i < args.size(); ++i) {
      const Member* m = args[i].m;
      if (m->section == Section::kInput) {
        Place tgt;
        tgt.type = m->type;
        tgt.base = kMemBase;
        tgt.off = base_off + m->offset;
        inv.args.push_back(MakeAssign(std::move(tgt), std::move(values[i]), args[i].a->value->loc));
      } else if (m->section == Section::kInOut) {
        inv.args.push_back(BindInOut(*m, kMemBase, base_off + m->offset, *args[i].a->value, s));
      } else {
        inv.outs.push_back(BindOutput(*m, kMemBase, f->frame_off + m->offset, *args[i].a, s));
      }
    }
    if (s.func) s.func->callees.push_back(f);
    CallResult res;
    if (!f->ret) {
      if (!as_stmt) Fail(call.loc, "ST047", "function " + f->text + " returns no value");
      auto st = std::make_unique<FuncCallStmt>();
      st->call = std::move(inv);
      res.stmt = std::move(st);
      return res;
    }
    TExpr r;
    r.type = f->ret;
    r.has_call = true;
    r.node = WithScalar(f->ret->kind, [&]<class T, class V>() -> ExprUP {
      auto n = std::make_unique<FuncCallNode<T, V>>();
      n->call = std::move(inv);
      return n;
    });
    if (as_stmt) {
      auto st = std::make_unique<EvalStmt>();
      st->kind = EvalKind(f->ret->kind);
      st->e = std::move(r.node);
      res.stmt = std::move(st);
    } else {
      res.value = std::move(r);
    }
    return res;
  }

  TExpr CompileCallExpr(const Expr& call, Scope& s) {
    const Expr& callee = *call.kids[0];
    if (callee.kind == ExprKind::kName && !callee.hash && !IsVariable(callee.name, s)) {
      if (auto it = funcs_.find(callee.name); it != funcs_.end()) {
        if (s.init_mode) Fail(call.loc, "ST053", "initial value must be a constant expression");
        return std::move(CompileUserCall(it->second, call, s, false).value);
      }
      return CompileBuiltin(callee, call, s);
    }
    Fail(callee.loc, "ST040",
         "function block '" + callee.text +
             "' can only be called as a statement; read its outputs as inst.Q");
  }

  // Maps (formal or positional) arguments of a standard function to their slots.
  std::vector<TExpr> BuiltinArgs(const Expr& call, Scope& s, const std::vector<std::string>& names,
                                 bool variadic, const std::string& fname, size_t min_args) {
    std::vector<std::optional<TExpr>> slots;
    size_t pos = 0;
    for (const Arg& a : call.args) {
      if (a.output) Fail(a.loc, "ST042", fname + " has no output parameter '" + a.text + "'");
      size_t idx;
      if (a.name.empty()) {
        idx = pos++;
      } else {
        auto it = std::find(names.begin(), names.end(), a.name);
        if (it != names.end()) {
          idx = static_cast<size_t>(it - names.begin());
        } else if (variadic && a.name.size() > 2 && a.name.rfind("IN", 0) == 0 &&
                   std::all_of(a.name.begin() + 2, a.name.end(), ::isdigit)) {
          // MIN/MAX: IN1..INn ; MUX: K, IN0..INn
          int n = std::stoi(a.name.substr(2));
          bool mux = !names.empty() && names[0] == "K";
          idx = static_cast<size_t>(mux ? n + 1 : n - 1);
        } else {
          Fail(a.loc, "ST042", fname + " has no parameter '" + a.text + "'");
        }
      }
      if (!variadic && idx >= names.size()) {
        Fail(a.loc, "ST041",
             "too many arguments for " + fname + " (expects " + std::to_string(names.size()) + ")");
      }
      if (slots.size() <= idx) slots.resize(idx + 1);
      if (slots[idx])
        Fail(a.loc, "ST042",
             "argument " + std::to_string(idx + 1) + " of " + fname + " given twice");
      slots[idx] = CompileExpr(*a.value, s);
    }
    size_t need = variadic ? std::max(min_args, slots.size()) : names.size();
    if (slots.size() < need) slots.resize(need);
    std::vector<TExpr> out;
    for (size_t i = 0; i < slots.size(); ++i) {
      if (!slots[i]) {
        Fail(call.loc, "ST041",
             fname + " expects " + (variadic ? "at least " : "") + std::to_string(need) +
                 " argument(s), got " + std::to_string(call.args.size()));
      }
      out.push_back(std::move(*slots[i]));
    }
    return out;
  }

  /// Common type of several operands (literals adapt; all-literal -> LINT or LREAL).
  const Type* CommonOf(std::vector<TExpr*> xs, const std::string& fname, const Loc& loc,
                       const Type* hint = nullptr) {
    const Type* t = nullptr;
    bool any_real_lit = false;
    for (TExpr* x : xs) {
      if (x->IsLit()) {
        any_real_lit |= x->lit_real;
        continue;
      }
      if (!IsElementary(x->type->kind))
        Fail(x->loc, "ST043", fname + ": " + x->type->name + " is not elementary");
      if (!t) {
        t = x->type;
      } else {
        TExpr a, b;
        a.type = t;
        b.type = x->type;
        t = Common(a, b, fname, x->loc);
      }
    }
    if (!t && hint && IsElementary(hint->kind) &&
        (any_real_lit ? IsReal(hint->kind) : (IsIntLike(hint->kind) || IsReal(hint->kind)))) {
      t = hint;
    }
    if (!t) t = any_real_lit ? lreal_t_ : lint_t_;
    if (any_real_lit && IsIntLike(t->kind))
      Fail(loc, "ST043", fname + ": cannot mix a real literal with " + t->name);
    return t;
  }

  TExpr FinishBuiltin(TExpr r, const Loc& loc) {
    r.loc = loc;
    if (r.node) r.node->loc = AddLoc(loc);
    Fold(r, loc);
    return r;
  }

  TExpr RealArg(TExpr x, const std::string& fname) {
    if (x.IsLit()) return Coerce(std::move(x), lreal_t_, x.loc);
    if (!IsReal(x.type->kind)) {
      Fail(x.loc, "ST043",
           fname + " expects ANY_REAL, got " + x.type->name + " (convert with " + x.type->name +
               "_TO_REAL)");
    }
    Materialize(x);
    return x;
  }

  TExpr CompileBuiltin(const Expr& callee, const Expr& call, Scope& s) {
    const std::string& n = callee.name;
    const std::string& text = callee.text;
    static const std::map<std::string, MathFn> kMath = {
        {"SQRT", MathFn::kSqrt}, {"LN", MathFn::kLn},     {"LOG", MathFn::kLog},
        {"EXP", MathFn::kExp},   {"SIN", MathFn::kSin},   {"COS", MathFn::kCos},
        {"TAN", MathFn::kTan},   {"ASIN", MathFn::kAsin}, {"ACOS", MathFn::kAcos},
        {"ATAN", MathFn::kAtan}};
    TExpr r;
    if (n == "__NOW") {
      BuiltinArgs(call, s, {}, false, text, 0);
      r.type = time_t_;
      r.node = std::make_unique<NowNode>();
      return r;
    }
    if (auto it = kMath.find(n); it != kMath.end()) {
      auto args = BuiltinArgs(call, s, {"IN"}, false, text, 1);
      TExpr x = RealArg(std::move(args[0]), text);
      r.type = x.type;
      r.is_const = x.is_const;
      r.has_call = x.has_call;
      MathFn fn = it->second;
      r.node = WithReal(x.type->kind, [&]<class R>() -> ExprUP {
        switch (fn) {
          case MathFn::kSqrt:
            return std::make_unique<Math1<R, MathFn::kSqrt>>(std::move(x.node));
          case MathFn::kLn:
            return std::make_unique<Math1<R, MathFn::kLn>>(std::move(x.node));
          case MathFn::kLog:
            return std::make_unique<Math1<R, MathFn::kLog>>(std::move(x.node));
          case MathFn::kExp:
            return std::make_unique<Math1<R, MathFn::kExp>>(std::move(x.node));
          case MathFn::kSin:
            return std::make_unique<Math1<R, MathFn::kSin>>(std::move(x.node));
          case MathFn::kCos:
            return std::make_unique<Math1<R, MathFn::kCos>>(std::move(x.node));
          case MathFn::kTan:
            return std::make_unique<Math1<R, MathFn::kTan>>(std::move(x.node));
          case MathFn::kAsin:
            return std::make_unique<Math1<R, MathFn::kAsin>>(std::move(x.node));
          case MathFn::kAcos:
            return std::make_unique<Math1<R, MathFn::kAcos>>(std::move(x.node));
          default:
            return std::make_unique<Math1<R, MathFn::kAtan>>(std::move(x.node));
        }
      });
      return FinishBuiltin(std::move(r), call.loc);
    }
    if (n == "ABS") {
      auto args = BuiltinArgs(call, s, {"IN"}, false, text, 1);
      TExpr x = std::move(args[0]);
      if (x.IsLit()) {
        x.ival = x.ival < 0 ? -x.ival : x.ival;
        x.rval = std::fabs(x.rval);
        return x;
      }
      Materialize(x);
      const TK k = x.type->kind;
      r.type = x.type;
      r.is_const = x.is_const;
      r.has_call = x.has_call;
      if (IsInt(k)) {
        r.node = WithInt(
            k, [&]<class T>() -> ExprUP { return std::make_unique<AbsI<T>>(std::move(x.node)); });
      } else if (IsReal(k)) {
        r.node = WithReal(k, [&]<class R>() -> ExprUP {
          return std::make_unique<Math1<R, MathFn::kAbs>>(std::move(x.node));
        });
      } else {
        Fail(x.loc, "ST043", "ABS expects ANY_NUM, got " + x.type->name);
      }
      return FinishBuiltin(std::move(r), call.loc);
    }
    if (n == "EXPT") {
      auto args = BuiltinArgs(call, s, {"IN1", "IN2"}, false, text, 2);
      if (args[0].IsLit() && args[1].IsLit()) return FoldLits("**", args[0], args[1], call.loc);
      return CompilePow(std::move(args[0]), std::move(args[1]), call.loc);
    }
    if (n == "MOVE") {
      auto args = BuiltinArgs(call, s, {"IN"}, false, text, 1);
      if (args[0].IsLit()) return std::move(args[0]);
      Materialize(args[0]);
      return std::move(args[0]);
    }
    if (n == "MIN" || n == "MAX" || n == "LIMIT") {
      const bool lim = n == "LIMIT";
      auto args = lim ? BuiltinArgs(call, s, {"MN", "IN", "MX"}, false, text, 3)
                      : BuiltinArgs(call, s, {}, true, text, 2);
      std::vector<TExpr*> ptrs;
      for (TExpr& a : args) ptrs.push_back(&a);
      const bool all_lit =
          std::all_of(args.begin(), args.end(), [](const TExpr& a) { return a.IsLit(); });
      const Type* t = CommonOf(ptrs, text, call.loc);
      if (t->kind == TK::kBool || t->kind == TK::kEnum)
        Fail(call.loc, "ST043", text + " not defined for " + t->name);
      r.type = t;
      r.is_const = true;
      std::vector<ExprUP> nodes;
      for (TExpr& a : args) {
        TExpr c = Coerce(std::move(a), t, a.loc);
        r.is_const &= c.is_const;
        r.has_call |= c.has_call;
        nodes.push_back(std::move(c.node));
      }
      const bool u = IsU64(t->kind);
      r.node = [&]() -> ExprUP {
        auto build = [&]<class V, bool U>() -> ExprUP {
          if (lim) {
            auto l = std::make_unique<Limit<V, U>>();
            l->mn = std::move(nodes[0]);
            l->in = std::move(nodes[1]);
            l->mx = std::move(nodes[2]);
            return l;
          }
          if (n == "MAX") {
            auto m = std::make_unique<MinMax<V, true, U>>();
            m->args = std::move(nodes);
            return m;
          }
          auto m = std::make_unique<MinMax<V, false, U>>();
          m->args = std::move(nodes);
          return m;
        };
        switch (EvalKind(t->kind)) {
          case 1:
            return u ? build.template operator()<int64_t, true>()
                     : build.template operator()<int64_t, false>();
          case 2:
            return build.template operator()<float, false>();
          default:
            return build.template operator()<double, false>();
        }
      }();
      TExpr out = FinishBuiltin(std::move(r), call.loc);
      if (all_lit) {  // keep literals untyped so the context decides
        Ctx c;
        TExpr l;
        l.is_const = true;
        if (IsReal(t->kind)) {
          l.lit_real = true;
          l.rval = out.node->D(c);
        } else {
          l.ival = out.node->I(c);
        }
        return l;
      }
      return out;
    }
    if (n == "SEL") {
      auto args = BuiltinArgs(call, s, {"G", "IN0", "IN1"}, false, text, 3);
      TExpr g = CompileCondFrom(std::move(args[0]), "SEL selector G");
      const Type* t = CommonOf({&args[1], &args[2]}, text, call.loc, s.hint);
      TExpr a = Coerce(std::move(args[1]), t, call.loc),
            b = Coerce(std::move(args[2]), t, call.loc);
      r.type = t;
      r.is_const = g.is_const && a.is_const && b.is_const;
      r.has_call = g.has_call || a.has_call || b.has_call;
      r.node = WithScalar(t->kind, [&]<class T, class V>() -> ExprUP {
        auto sel = std::make_unique<Sel<V>>();
        sel->g = std::move(g.node);
        sel->in0 = std::move(a.node);
        sel->in1 = std::move(b.node);
        return sel;
      });
      return FinishBuiltin(std::move(r), call.loc);
    }
    if (n == "MUX") {
      auto args = BuiltinArgs(call, s, {"K"}, true, text, 2);
      TExpr k = std::move(args[0]);
      if (k.IsLit()) k = Coerce(std::move(k), lint_t_, k.loc);
      if (!IsIntLike(k.type->kind)) Fail(k.loc, "ST043", "MUX selector K must be an integer");
      Materialize(k);
      std::vector<TExpr*> ptrs;
      for (size_t i = 1; i < args.size(); ++i) ptrs.push_back(&args[i]);
      const Type* t = CommonOf(ptrs, text, call.loc, s.hint);
      r.type = t;
      r.is_const = k.is_const;
      r.has_call = k.has_call;
      std::vector<ExprUP> ins;
      for (size_t i = 1; i < args.size(); ++i) {
        TExpr c = Coerce(std::move(args[i]), t, call.loc);
        r.is_const &= c.is_const;
        r.has_call |= c.has_call;
        ins.push_back(std::move(c.node));
      }
      r.node = WithScalar(t->kind, [&]<class T, class V>() -> ExprUP {
        auto m = std::make_unique<Mux<V>>();
        m->sel = std::move(k.node);
        m->ins = std::move(ins);
        return m;
      });
      return FinishBuiltin(std::move(r), call.loc);
    }
    if (n == "SHL" || n == "SHR" || n == "ROL" || n == "ROR") {
      auto args = BuiltinArgs(call, s, {"IN", "N"}, false, text, 2);
      TExpr x = std::move(args[0]);
      if (x.IsLit()) Fail(x.loc, "ST043", text + " needs a typed operand (e.g. WORD#16#00FF)");
      if (!IsIntLike(x.type->kind))
        Fail(x.loc, "ST043", text + " expects ANY_BIT, got " + x.type->name);
      Materialize(x);
      TExpr y = std::move(args[1]);
      if (y.IsLit()) y = Coerce(std::move(y), lint_t_, y.loc);
      if (!IsIntLike(y.type->kind)) Fail(y.loc, "ST043", text + ": N must be an integer");
      Materialize(y);
      r.type = x.type;
      r.is_const = x.is_const && y.is_const;
      r.has_call = x.has_call || y.has_call;
      r.node = WithInt(x.type->kind, [&]<class T>() -> ExprUP {
        if (n == "SHL")
          return std::make_unique<Shift<T, ShOp::kShl>>(std::move(x.node), std::move(y.node));
        if (n == "SHR")
          return std::make_unique<Shift<T, ShOp::kShr>>(std::move(x.node), std::move(y.node));
        if (n == "ROL")
          return std::make_unique<Shift<T, ShOp::kRol>>(std::move(x.node), std::move(y.node));
        return std::make_unique<Shift<T, ShOp::kRor>>(std::move(x.node), std::move(y.node));
      });
      return FinishBuiltin(std::move(r), call.loc);
    }
    // TRUNC, ROUND, <REAL>_TRUNC_<INT>
    {
      std::string from_name, to_name = "DINT";
      bool trunc = false, conv = false;
      if (n == "TRUNC" || n == "ROUND") {
        trunc = n == "TRUNC";
        conv = true;
      } else if (size_t p = n.find("_TRUNC_"); p != std::string::npos) {
        from_name = n.substr(0, p);
        to_name = n.substr(p + 7);
        trunc = true;
        conv = true;
      }
      if (conv) {
        const Type* to = FindElem(to_name);
        if (!to || !IsInt(to->kind) ||
            (!from_name.empty() && (!FindElem(from_name) || !IsReal(FindElem(from_name)->kind)))) {
          Fail(callee.loc, "ST040", "unknown function '" + text + "'");
        }
        auto args = BuiltinArgs(call, s, {"IN"}, false, text, 1);
        TExpr x = from_name.empty() ? RealArg(std::move(args[0]), text)
                                    : Coerce(std::move(args[0]), FindElem(from_name), call.loc);
        r.type = to;
        r.is_const = x.is_const;
        r.has_call = x.has_call;
        r.node = WithReal(x.type->kind, [&]<class R>() -> ExprUP {
          return WithInt(to->kind, [&]<class T>() -> ExprUP {
            if (trunc) return Cv<R, int64_t, FnRToI<T, R, true>>(std::move(x.node), x.type->kind);
            return Cv<R, int64_t, FnRToI<T, R, false>>(std::move(x.node), x.type->kind);
          });
        });
        return FinishBuiltin(std::move(r), call.loc);
      }
    }
    // <A>_TO_<B> and TO_<B>
    {
      const Type* from = nullptr;
      const Type* to = nullptr;
      bool generic = false;
      if (n.rfind("TO_", 0) == 0) {
        to = FindElem(n.substr(3));
        generic = true;
      } else if (size_t p = n.find("_TO_"); p != std::string::npos) {
        from = FindElem(n.substr(0, p));
        to = FindElem(n.substr(p + 4));
        if (!from) to = nullptr;
      }
      if (to) {
        auto args = BuiltinArgs(call, s, {"IN"}, false, text, 1);
        TExpr x = std::move(args[0]);
        if (generic) {
          if (x.IsLit()) x = Coerce(std::move(x), x.lit_real ? lreal_t_ : lint_t_, x.loc);
          if (!IsElementary(x.type->kind))
            Fail(x.loc, "ST043", text + ": cannot convert " + x.type->name);
          Materialize(x);
        } else {
          x = Coerce(std::move(x), from, x.loc);
        }
        r.type = to;
        r.is_const = x.is_const;
        r.has_call = x.has_call;
        r.node = MakeConv(std::move(x.node), x.type->kind, to->kind);
        if (!r.node)
          Fail(call.loc, "ST043", "no conversion from " + x.type->name + " to " + to->name);
        return FinishBuiltin(std::move(r), call.loc);
      }
    }
    if (pous_.count(n)) {
      Fail(callee.loc, "ST040",
           "'" + text + "' is a function block type: declare an instance and call that");
    }
    Fail(callee.loc, "ST040", "unknown function '" + text + "'");
  }

  TExpr CompileCondFrom(TExpr c, const char* what) {
    if (c.IsLit() || c.type->kind != TK::kBool) {
      Fail(c.loc, "ST032", std::string(what) + " must be BOOL, found " + TypeName(c));
    }
    Materialize(c);
    return c;
  }
};

}  // namespace

}  // namespace hils::plc::st

namespace hils::plc {

std::shared_ptr<const CompiledProgram> Compile(const std::vector<SourceFile>& files,
                                               const std::string& program) {
  auto p = std::make_shared<CompiledProgram>();
  p->files = files;
  p->files.push_back(SourceFile{st::kStdlibPath, st::kStdlibSource});
  p->locs.push_back(st::Loc{});
  st::Compiler c(*p);
  c.Run(program);
  if (!c.diags.empty()) throw CompileError(std::move(c.diags));
  return p;
}

}  // namespace hils::plc
