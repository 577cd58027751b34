// ST compiler stage: declarations (TYPEs, POUs, VAR_GLOBALs), type resolution, initial values
// and memory layout; recursion check.
#include <algorithm>
#include <cstring>
#include <functional>

#include "plc_emulator/st/compiler_impl.h"

namespace hils::plc::st::detail {

void Compiler::MakeElementary() {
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
      {"TIME", TK::kTime, 8},   {"TOD", TK::kTod, 4},     {"DATE", TK::kDate, 2}};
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
  types_["TIME_OF_DAY"] = types_["TOD"];
  Type* v = NewType();  // not in types_: only a VAR_IN_OUT may name it (AddDecl)
  v->kind = TK::kVariant;
  v->name = "VARIANT";
  v->size = 16;
  v->align = 8;
  v->done = true;
  variant_t_ = v;
  bool_t_ = types_["BOOL"];
  lint_t_ = types_["LINT"];
  dint_t_ = types_["DINT"];
  real_t_ = types_["REAL"];
  lreal_t_ = types_["LREAL"];
  time_t_ = types_["TIME"];
}

void Compiler::RegisterDecls() {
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
    for (const DataBlock& db : u.dbs) claim(db.name, db.text, db.loc);  // one namespace
  }
}

const Type* Compiler::FindElem(const std::string& upper) const {
  auto it = types_.find(upper);
  return it == types_.end() ? nullptr : it->second;
}

const Type* Compiler::ResolveNamed(const std::string& name, const std::string& text,
                                   const Loc& loc) {
  if (const Type* t = FindElem(name)) return t;
  if (auto it = type_decls_.find(name); it != type_decls_.end())
    return ResolveTypeDecl(*it->second);
  if (auto it = pous_.find(name); it != pous_.end()) {
    if (it->second->kind == PouKind::kFunctionBlock) return ResolveFb(*it->second);
    const PouKind k = it->second->kind;
    Fail(loc, "ST022",
         "'" + text + "' is a" +
             (k == PouKind::kProgram             ? " PROGRAM"
              : k == PouKind::kOrganizationBlock ? "n ORGANIZATION_BLOCK"
                                                 : " FUNCTION") +
             ", not a type");
  }
  if (name == "VARIANT") {
    Fail(loc, "ST061", "VARIANT is only allowed as the type of a VAR_IN_OUT");
  }
  static const std::set<std::string> kUnsupported = {
      "ANY", "POINTER", "DB_ANY", "CHAR",          "WCHAR",  "LTOD",       "LTIME_OF_DAY",
      "DT",  "LDT",     "DTL",    "DATE_AND_TIME", "S5TIME", "ANY_POINTER"};
  if (kUnsupported.count(name)) {
    Fail(loc, "ST070", "type " + text + " is not supported (see docs/st_language.md)");
  }
  CheckUnsupportedInstruction(name, loc);  // ST071: e.g. an instance of TSEND_C
  Fail(loc, "ST022", "unknown type '" + text + "'");
}

const Type* Compiler::ResolveType(const TypeSpec& s, Scope& cs) {
  switch (s.kind) {
    case TypeSpecKind::kNamed:
      return ResolveNamed(s.name, s.text, s.loc);
    case TypeSpecKind::kString:
      return ResolveStringType(s, cs);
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
        if (elem->size)
          std::memcpy(t->defaults.data() + i * elem->size, elem->defaults.data(), elem->size);
      }
      t->done = true;
      return t;
    }
  }
  Fail(s.loc, "ST022", "bad type");
}

const Type* Compiler::MakeEnum(const std::string& name, const TypeSpec& s, Scope& cs) {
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

const Type* Compiler::ResolveTypeDecl(const TypeDecl& d) {
  if (auto it = resolved_decls_.find(&d); it != resolved_decls_.end()) return it->second;
  if (!resolving_.insert(&d).second) Fail(d.loc, "ST025", "type '" + d.text + "' contains itself");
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
void Compiler::AddDecl(Type* t, const VarDecl& d, bool is_function) {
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
  const bool variant = d.type->kind == TypeSpecKind::kNamed && d.type->name == "VARIANT";
  if (variant && d.section != Section::kInOut) {
    Fail(d.type->loc, "ST061", "VARIANT is only allowed as the type of a VAR_IN_OUT");
  }
  const Type* mt = variant ? variant_t_ : ResolveType(*d.type, cs);
  if (t->Find(d.name)) Fail(d.loc, "ST021", "'" + d.text + "' is declared twice");
  // Siemens system data types (IEC_TIMER, IEC_COUNTER, ...) may be members of a STRUCT/DB and
  // VAR_IN_OUTs of a FUNCTION (an FC that runs a timer it is given).
  const bool sys_ok = IsSystemDataType(mt) && (!is_function || d.section == Section::kInOut);
  if (mt->kind == TK::kFb && (is_function || t->kind == TK::kStruct) && !sys_ok) {
    Fail(d.type->loc, "ST026",
         std::string("a FUNCTION_BLOCK instance cannot be declared in a ") +
             (is_function ? "FUNCTION" : "STRUCT"));
  }
  const bool inout = d.section == Section::kInOut;
  const uint32_t size = variant ? 16 : inout ? 8 : mt->size;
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
  if (!inout && mt->size) std::memcpy(t->defaults.data() + m.offset, mt->defaults.data(), mt->size);
  t->members.push_back(m);
  if (d.init) {
    if (inout) Fail(d.init->loc, "ST058", "a VAR_IN_OUT cannot have an initial value");
    ApplyInit(mt, *d.init, t->defaults, m.offset, cs);
  }
  if (d.constant && !IsElementary(mt->kind) && !IsString(mt->kind) && mt->kind != TK::kArray &&
      mt->kind != TK::kStruct) {
    Fail(d.loc, "ST027", "CONSTANT needs an elementary, string, array or struct type");
  }
}

void Compiler::FinishComposite(Type* t) {
  t->size = AlignUp(t->size, t->align);
  t->defaults.resize(t->size);
  t->done = true;
}

void Compiler::ApplyInit(const Type* t, const Init& in, std::vector<uint8_t>& buf, uint32_t off,
                         Scope& cs) {
  switch (in.kind) {
    case InitKind::kExpr: {
      if (IsString(t->kind)) {
        StringInit(t, *in.expr, buf.data() + off, cs);
        return;
      }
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

void Compiler::LayoutGlobals() {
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
        if (t->size) std::memcpy(P.image.data() + m.offset, t->defaults.data(), t->size);
        if (d.init) ApplyInit(t, *d.init, P.image, m.offset, cs);
        P.globals.push_back(m);
      });
    }
  }
  for (const Unit& u : P.units) {
    for (const DataBlock& db : u.dbs) Guard([&] { LayoutDataBlock(db); });
  }
}

// A DATA_BLOCK is a global: of a UDT / FB type (instance DB) or of the struct of its VAR
// section; start values: the type's defaults, the declaration initialisers, then BEGIN.
void Compiler::LayoutDataBlock(const DataBlock& db) {
  for (const Member& g : P.globals) {
    if (g.name == db.name) {
      Fail(db.loc, "ST021", "'" + db.text + "' is already declared (VAR_GLOBAL or DATA_BLOCK)");
    }
  }
  Scope cs;
  cs.init_mode = true;
  const Type* t = nullptr;
  if (db.type) {
    t = ResolveType(*db.type, cs);
    if (t->kind != TK::kStruct && t->kind != TK::kFb) {
      Fail(db.type->loc, "ST022",
           "a DATA_BLOCK's type must be a STRUCT type (UDT) or a FUNCTION_BLOCK, not " + t->name);
    }
  } else {
    Type* st = NewType();
    st->kind = TK::kStruct;
    st->name = db.text;
    for (const VarDecl& d : db.vars) {
      Guard([&] {
        if (d.constant) {
          Fail(d.loc, "ST027",
               "a DATA_BLOCK has no constants (declare them in VAR_GLOBAL CONSTANT)");
        }
        AddDecl(st, d, false);
      });
    }
    FinishComposite(st);
    t = st;
  }
  Member m;
  m.name = db.name;
  m.text = db.text;
  m.type = t;
  m.section = Section::kGlobal;
  m.retain = db.retain;
  m.db = true;
  m.loc = db.loc;
  m.offset = AllocMem(t->size, t->align);
  if (t->size) std::memcpy(P.image.data() + m.offset, t->defaults.data(), t->size);
  for (const StmtPtr& st : db.start_values) Guard([&] { ApplyStartValue(*st, t, m.offset); });
  P.globals.push_back(m);
}

// BEGIN part of a DATA_BLOCK: `path := constant;` relative to the DB.
void Compiler::ApplyStartValue(const Stmt& st, const Type* t, uint32_t off) {
  Scope cs;
  cs.init_mode = true;
  auto [mt, moff] = ConstPath(*st.a, t, cs);
  if (IsString(mt->kind)) {
    StringInit(mt, *st.b, P.image.data() + off + moff, cs);
    return;
  }
  if (!IsElementary(mt->kind)) {
    Fail(st.a->loc, "ST058", "a start value needs an elementary member, not " + mt->name);
  }
  TExpr e = Coerce(CompileExpr(*st.b, cs), mt, st.b->loc);
  if (!e.is_const) Fail(st.b->loc, "ST053", "a start value must be a constant expression");
  StoreConst(e, P.image.data() + off + moff);
}

// `a.b[1, 2].c` with constant indices, relative to a value of type `root`.
std::pair<const Type*, uint32_t> Compiler::ConstPath(const Expr& e, const Type* root, Scope& cs) {
  auto member = [&](const Type* t, const Expr& at) -> std::pair<const Type*, uint32_t> {
    if (t->kind != TK::kStruct && t->kind != TK::kFb) {
      Fail(at.loc, "ST052", t->name + " has no members");
    }
    const Member* m = t->Find(at.name);
    if (!m || m->hidden || m->section == Section::kInOut || m->section == Section::kTemp) {
      Fail(at.loc, "ST052", "type " + t->name + " has no member '" + at.text + "'");
    }
    return {m->type, m->offset};
  };
  switch (e.kind) {
    case ExprKind::kName:
      if (e.hash) Fail(e.loc, "ST052", "a start value names a member of the DB, without '#'");
      return member(root, e);
    case ExprKind::kMember: {
      auto [t, off] = ConstPath(*e.kids[0], root, cs);
      auto [mt, moff] = member(t, e);
      return {mt, off + moff};
    }
    case ExprKind::kIndex: {
      auto [t, off] = ConstPath(*e.kids[0], root, cs);
      if (t->kind != TK::kArray) Fail(e.loc, "ST050", t->name + " is not an array");
      if (e.kids.size() - 1 != t->dims.size()) {
        Fail(e.loc, "ST050", t->name + " needs " + std::to_string(t->dims.size()) + " index(es)");
      }
      for (size_t d = 0; d < t->dims.size(); ++d) {
        int64_t v = ConstInt(*e.kids[d + 1], cs);
        if (v < t->dims[d].first || v > t->dims[d].second) {
          Fail(e.kids[d + 1]->loc, "ST051",
               "index " + std::to_string(v) + " outside " + std::to_string(t->dims[d].first) +
                   ".." + std::to_string(t->dims[d].second));
        }
        off += static_cast<uint32_t>(v - t->dims[d].first) * t->strides[d];
      }
      return {t->elem, off};
    }
    default:
      Fail(e.loc, "ST058", "a start value is 'member := value;'");
  }
}

Type* Compiler::ResolveFb(const Pou& pou) {
  if (auto it = fb_types_.find(pou.name); it != fb_types_.end()) return it->second;
  if (!fb_in_progress_.insert(&pou).second) {
    Fail(pou.loc, "ST025", "FUNCTION_BLOCK '" + pou.text + "' contains an instance of itself");
  }
  Type* t = NewType();
  t->kind = TK::kFb;
  t->name = pou.text;
  t->is_program = pou.kind == PouKind::kProgram || pou.kind == PouKind::kOrganizationBlock;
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
  if (auto it = system_pous_.find(&pou); it != system_pous_.end()) {
    SystemBlockType& bt = P.system_types.emplace_back();
    bt.def = *it->second;
    bt.type = t;
    for (const Member& m : t->members) bt.members.emplace(m.name, &m);
    t->system = &bt;
  }
  fb_in_progress_.erase(&pou);
  fb_types_[pou.name] = t;
  return t;
}

void Compiler::LayoutFunction(const Pou& pou) {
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
    if (!IsElementary(f->ret->kind) && !IsString(f->ret->kind)) {
      Fail(pou.ret->loc, "ST026",
           "a FUNCTION must return an elementary or string type (use VAR_OUTPUT)");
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
    // The result's initial value (a STRING's header holds its maximum length).
    if (f->ret->size)
      std::memcpy(fr->defaults.data() + m.offset, f->ret->defaults.data(), f->ret->size);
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

void Compiler::CollectRetain(const Type* t, uint32_t base) {
  for (const Member& m : t->members) {
    if (m.section == Section::kInOut) continue;
    if (m.retain) {
      P.retain_ranges.emplace_back(base + m.offset, m.type->size);
    } else if (m.type->kind == TK::kFb) {
      CollectRetain(m.type, base + m.offset);
    }
  }
}

void Compiler::CheckRecursion() {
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
        Report(
            StError{"ST045",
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

}  // namespace hils::plc::st::detail
