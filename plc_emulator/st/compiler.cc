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

void Compiler::ParseAll() {
  P.units.resize(P.files.size());
  for (size_t i = 0; i < P.files.size(); ++i) {
    try {
      P.units[i] = Parse(Lex(P.files[i].text, static_cast<int>(i)));
    } catch (const StError& e) {
      Report(e);
    }
  }
}

}  // namespace hils::plc::st::detail

namespace hils::plc {

std::shared_ptr<const CompiledProgram> Compile(const std::vector<SourceFile>& files,
                                               const std::string& program) {
  auto p = std::make_shared<CompiledProgram>();
  p->files = files;
  p->files.push_back(SourceFile{st::kStdlibPath, st::kStdlibSource});
  p->locs.push_back(st::Loc{});
  st::detail::Compiler c(*p);
  c.Run(program);
  if (!c.diags.empty()) throw CompileError(std::move(c.diags));
  return p;
}

}  // namespace hils::plc
