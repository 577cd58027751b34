// The ST compiler's driver: parse every file, then run the stages (compiler_impl.h) in order
// and lay out the root PROGRAM.
#include <cctype>
#include <cstring>

#include "plc_emulator/st/compiler_impl.h"
#include "plc_emulator/st/stdlib.h"

namespace hils::plc::st::detail {

void Compiler::Run(const std::string& program) {
  ParseAll();
  if (!diags.empty()) return;
  MakeElementary();
  RegisterDecls();
  if (!diags.empty()) return;
  // The lambdas take the element, not a structured binding (clang 14 cannot capture those).
  for (auto& entry : type_decls_) {
    Guard([&] { ResolveTypeDecl(*entry.second); });
  }
  LayoutGlobals();
  LayoutAreas();
  LayoutTags();
  for (auto& entry : pous_) {
    auto& pou = entry.second;
    if (pou->kind != PouKind::kFunction) Guard([&] { ResolveFb(*pou); });
  }
  for (auto& entry : pous_) {
    auto& pou = entry.second;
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
  LayoutObs();
  if (!SelectRoot(program)) return;
  P.mem_size = AlignUp(static_cast<uint32_t>(P.image.size()), 8);
  P.image.resize(P.mem_size);
  for (const Member& g : P.globals) {
    if (g.retain) {
      P.retain_ranges.emplace_back(g.offset, g.type->size);
    } else if (g.db) {
      CollectRetain(g.type, g.offset);  // VAR RETAIN members of a DB / instance DB
    }
  }
}

// Every ORGANIZATION_BLOCK gets its instance memory (run by Scan when it is the root, by
// ProgramInstance::RunBlock otherwise); `Initial_Call : BOOL` starts TRUE.
void Compiler::LayoutObs() {
  for (auto& [name, pou] : pous_) {
    if (pou->kind != PouKind::kOrganizationBlock) continue;
    const Type* t = fb_types_[name];
    ObInstance ob;
    ob.name = name;
    ob.text = pou->text;
    ob.type = t;
    ob.off = AllocMem(t->size, t->align);
    if (t->size) std::memcpy(P.image.data() + ob.off, t->defaults.data(), t->size);
    if (const Member* ic = t->Find("INITIAL_CALL");
        ic && ic->type->kind == TK::kBool && ic->section == Section::kInput) {
      ob.initial_call_off = ob.off + ic->offset;
      P.image[ob.off + ic->offset] = 1;
    }
    CollectRetain(t, ob.off);
    P.obs.push_back(ob);
  }
}

// The root instance: a PROGRAM (laid out now) or an ORGANIZATION_BLOCK (laid out by LayoutObs).
// An empty name selects the only ORGANIZATION_BLOCK of sources without a PROGRAM.
bool Compiler::SelectRoot(const std::string& program) {
  std::string up = program;
  for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  bool any_program = false;
  for (auto& [name, pou] : pous_) any_program |= pou->kind == PouKind::kProgram;
  if (up.empty() && !any_program && P.obs.size() == 1) up = P.obs[0].name;
  auto it = pous_.find(up);
  if (it == pous_.end() ||
      (it->second->kind != PouKind::kProgram && it->second->kind != PouKind::kOrganizationBlock)) {
    std::string avail;
    for (auto& [name, pou] : pous_) {
      if (pou->kind == PouKind::kProgram || pou->kind == PouKind::kOrganizationBlock) {
        avail += (avail.empty() ? "" : ", ") + pou->text;
      }
    }
    Diagnostic d;
    d.code = "ST024";
    d.severity = "error";
    d.message =
        (program.empty() ? std::string("no PROGRAM selected")
                         : (P.obs.empty() ? "PROGRAM '" : "PROGRAM or ORGANIZATION_BLOCK '") +
                               program + "' not found") +
        (avail.empty() ? std::string(" (no PROGRAM in the sources)")
                       : " (available: " + avail + ")");
    diags.push_back(d);
    return false;
  }
  const Type* root = fb_types_[up];
  P.root = root;
  if (it->second->kind == PouKind::kOrganizationBlock) {
    for (const ObInstance& ob : P.obs) {
      if (ob.name == up) {
        P.root_off = ob.off;
        P.root_initial_call_off = ob.initial_call_off;
      }
    }
    return true;
  }
  P.root_off = AllocMem(root->size, root->align);
  if (root->size) std::memcpy(P.image.data() + P.root_off, root->defaults.data(), root->size);
  CollectRetain(root, P.root_off);
  return true;
}

void Compiler::ParseAll() {
  P.units.resize(P.files.size());
  for (size_t i = 0; i < P.files.size(); ++i) {
    if (IsTagTablePath(P.files[i].path)) {  // a PLC tag table: compile_areas.cc
      ParseTagTable(i);
      continue;
    }
    const std::string& path = P.files[i].path;
    if (path.size() >= 5 && (path.compare(path.size() - 5, 5, ".xlsx") == 0 ||
                             path.compare(path.size() - 5, 5, ".XLSX") == 0)) {
      Report(StError{"ST077",
                     "a TIA tag table export (.xlsx) is read as CSV: convert it first with "
                     "/usr/bin/python3 scripts/tia_tags_to_csv.py " +
                         path + " > tags.csv (docs/scl_memory_areas.md)",
                     Loc{static_cast<int>(i), 0, 0, 1}});
      continue;
    }
    try {
      P.units[i] = Parse(Lex(P.files[i].text, static_cast<int>(i)));
    } catch (const StError& e) {
      Report(e);
    }
  }
  // SystemLibrary::blocks: one interface FUNCTION_BLOCK per file, from first_block_file_ on.
  if (!library_) return;
  for (size_t b = 0; b < library_->blocks.size(); ++b) {
    const size_t i = first_block_file_ + b;
    if (i >= P.units.size()) break;
    const Unit& u = P.units[i];
    for (const Pou& pou : u.pous) {
      if (pou.kind != PouKind::kFunctionBlock || !pou.body.empty()) {
        Report(StError{"ST070", "a system block interface is one FUNCTION_BLOCK with an empty body",
                       pou.loc});
        continue;
      }
      system_pous_[&pou] = &library_->blocks[b];
    }
    if (u.pous.size() != 1 || !u.types.empty() || !u.globals.empty() || !u.dbs.empty()) {
      Report(StError{"ST070", "a system block interface is one FUNCTION_BLOCK",
                     Loc{static_cast<int>(i), 1, 1, 1}});
    }
  }
}

}  // namespace hils::plc::st::detail

namespace hils::plc {

std::shared_ptr<const CompiledProgram> Compile(const std::vector<SourceFile>& files,
                                               const std::string& program,
                                               const SystemLibrary* library) {
  auto p = std::make_shared<CompiledProgram>();
  p->files = files;
  p->files.push_back(SourceFile{st::kStdlibPath, st::kStdlibSource});
  {
    std::vector<const std::string*> texts;
    for (const SourceFile& f : files) texts.push_back(&f.text);
    if (library) {
      for (const SystemTypeDef& t : library->types) texts.push_back(&t.type_st);
      for (const SystemBlockDef& b : library->blocks) texts.push_back(&b.interface_st);
    }
    std::string siemens = st::SiemensStdlibFor(texts);
    if (!siemens.empty())
      p->files.push_back(SourceFile{st::kSiemensStdlibPath, std::move(siemens)});
  }
  if (library) {
    for (const SystemTypeDef& t : library->types) {
      p->files.push_back(SourceFile{t.source_name, t.type_st});
    }
  }
  const size_t first_block = p->files.size();
  if (library) {
    for (const SystemBlockDef& b : library->blocks) {
      p->files.push_back(SourceFile{b.source_name, b.interface_st});
    }
  }
  p->locs.push_back(st::Loc{});
  st::detail::Compiler c(*p, library);
  c.set_first_block_file(first_block);
  c.Run(program);
  if (!c.diags.empty()) throw CompileError(std::move(c.diags));
  return p;
}

std::vector<std::string> OrganizationBlocks(const CompiledProgram& program) {
  std::vector<std::string> out;
  for (const st::ObInstance& ob : program.obs) out.push_back(ob.text);
  return out;
}

}  // namespace hils::plc
