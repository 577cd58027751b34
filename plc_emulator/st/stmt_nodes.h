// Closure-tree nodes of the ST engine (internal), part 2: statements. IF (and the fused IfT),
// CASE, loops and the watchdog, jumps, FUNCTION_BLOCK and FUNCTION calls. Include nodes.h.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "plc_emulator/st/expr_nodes.h"
#include "plc_emulator/st/vm.h"

namespace hils::plc::st {

inline void Tick(Ctx& c, uint32_t loc) {
  if (--c.budget < 0) {
    throw Fault{
        "ST102",
        "watchdog: more than " + std::to_string(c.budget_limit) + " loop iterations in one scan",
        loc};
  }
}

struct IfNode : StmtNode {
  struct Branch {
    ExprUP cond;  // null: the condition is the BOOL at self + off
    uint32_t off = 0;
    bool negate = false;
    Block body;
  };
  Flow Exec(Ctx& c) const override {
    for (const Branch& b : branches) {
      const bool v = b.cond ? b.cond->B(c) : (Ld<uint8_t>(c.self + b.off) != 0) != b.negate;
      if (v) return RunBlock(b.body, c);
    }
    return RunBlock(otherwise, c);
  }
  bool MayJump() const override {
    for (const Branch& b : branches) {
      if (st::MayJump(b.body)) return true;
    }
    return st::MayJump(otherwise);
  }
  void Add(ExprUP cond, Block body) {
    Branch b;
    if (auto* l = dynamic_cast<const SelfLoad<bool>*>(cond.get())) {
      b.off = l->off;
    } else if (auto* n = dynamic_cast<const NotB*>(cond.get());
               n && dynamic_cast<const SelfLoad<bool>*>(n->a.get())) {
      b.off = static_cast<const SelfLoad<bool>*>(n->a.get())->off;
      b.negate = true;
    } else {
      b.cond = std::move(cond);
    }
    b.body = std::move(body);
    branches.push_back(std::move(b));
  }
  std::vector<Branch> branches;
  Block otherwise;
};

/// Two-way IF whose condition node type C is known statically: C::Eval is called directly (and
/// inlined), so a comparison of leaf operands costs no virtual call. ELSIF chains are nested
/// IfT nodes in the ELSE block (same evaluation order and flow as IfNode).
template <class C>
struct IfT : StmtNode {
  Flow Exec(Ctx& c) const override {
    if (chained) {  // the branch's last statement continues with our next: one tail jump
      return (cond->Eval(c) ? first_t : first_e)->Exec(c);
    }
    const Block& b = cond->Eval(c) ? then_b : else_b;
    if (straight) {
      RunStraight(b, c);
      return this->Continue(c);
    }
    return RunBlock(b, c);  // not chained itself: next is End()
  }
  bool MayJump() const override { return !straight; }
  bool Chains() const override { return straight; }
  void SetNext(const StmtNode* n) override {
    this->next = n;
    if (chained) {
      if (then_b.empty()) {
        first_t = n;
      } else {
        then_b.back()->SetNext(n);
      }
      if (else_b.empty()) {
        first_e = n;
      } else {
        else_b.back()->SetNext(n);
      }
    }
  }
  std::unique_ptr<C> cond;
  Block then_b, else_b;
  // chained: where each branch starts (our successor when the branch is empty)
  const StmtNode* first_t = nullptr;
  const StmtNode* first_e = nullptr;
  bool straight = false;  // neither block can EXIT/CONTINUE/RETURN
  bool chained = false;   // both blocks linked by Chain()
};
template <class Derived>
StmtUP ExprOf<bool, Derived>::FuseIf(ExprUP& self, Block& t, Block& e) {
  auto n = std::make_unique<IfT<Derived>>();
  n->cond.reset(static_cast<Derived*>(self.release()));
  n->then_b = std::move(t);
  n->else_b = std::move(e);
  n->straight = !MayJump(n->then_b) && !MayJump(n->else_b);
  if (n->straight) {
    // Both or neither: Chain() leaves a block it refuses untouched, so undo is not needed
    // unless the first succeeded and the second did not.
    const bool t_ok = Chain(n->then_b);
    const bool e_ok = Chain(n->else_b);
    if (t_ok != e_ok) {
      for (StmtUP& s : t_ok ? n->then_b : n->else_b) s->SetNext(StmtNode::End());
    }
    n->chained = t_ok && e_ok;
    if (n->chained) {
      n->first_t = n->then_b.empty() ? n->next : n->then_b.front().get();
      n->first_e = n->else_b.empty() ? n->next : n->else_b.front().get();
    }
  }
  return n;
}

/// IF c THEN t ELSE e as a fused IfT (IF NOT x: x with the blocks swapped), IfNode otherwise.
inline StmtUP MakeIf(ExprUP cond, Block t, Block e) {
  if (auto* n = dynamic_cast<NotB*>(cond.get())) {
    ExprUP inner = std::move(n->a);
    cond = std::move(inner);
    std::swap(t, e);
  }
  ExprNode* raw = cond.get();
  if (StmtUP s = raw->FuseIf(cond, t, e)) return s;
  auto n = std::make_unique<IfNode>();
  n->Add(std::move(cond), std::move(t));
  n->otherwise = std::move(e);
  return n;
}

struct CaseNode : StmtNode {
  struct Range {
    int64_t lo, hi;
    uint32_t block;
  };
  Flow Exec(Ctx& c) const override {
    const int64_t v = sel->I(c);
    for (const Range& r : ranges) {
      bool hit = u64 ? (static_cast<uint64_t>(v) >= static_cast<uint64_t>(r.lo) &&
                        static_cast<uint64_t>(v) <= static_cast<uint64_t>(r.hi))
                     : (v >= r.lo && v <= r.hi);
      if (hit) return RunBlock(blocks[r.block], c);
    }
    return RunBlock(otherwise, c);
  }
  bool MayJump() const override {
    for (const Block& b : blocks) {
      if (st::MayJump(b)) return true;
    }
    return st::MayJump(otherwise);
  }
  ExprUP sel;
  std::vector<Range> ranges;
  std::vector<Block> blocks;
  Block otherwise;
  bool u64 = false;
};

template <class T, int B>
struct ForNode : StmtNode {
  Flow Exec(Ctx& c) const override {
    int64_t i = from->I(c);
    const int64_t end = to->I(c);
    const int64_t step = by ? by->I(c) : 1;
    if (step == 0) throw Fault{"ST104", "FOR loop step is zero", loc};
    uint8_t* var = BasePtr<B>(c) + off;
    while (step > 0 ? i <= end : i >= end) {
      St<T>(var, static_cast<T>(i));
      Tick(c, loc);
      Flow f = RunBlock(body, c);
      if (f == Flow::kExit) return Flow::kNext;
      if (f == Flow::kReturn) return f;
      if (__builtin_add_overflow(i, step, &i)) return Flow::kNext;
    }
    St<T>(var, static_cast<T>(i));
    return Flow::kNext;
  }
  bool MayJump() const override { return st::MayJump(body); }  // RETURN passes through
  uint32_t off = 0;
  ExprUP from, to, by;
  Block body;
};

struct WhileNode : StmtNode {
  Flow Exec(Ctx& c) const override {
    while (cond->B(c)) {
      Tick(c, loc);
      Flow f = RunBlock(body, c);
      if (f == Flow::kExit) break;
      if (f == Flow::kReturn) return f;
    }
    return Flow::kNext;
  }
  bool MayJump() const override { return st::MayJump(body); }  // RETURN passes through
  ExprUP cond;
  Block body;
};
struct RepeatNode : StmtNode {
  Flow Exec(Ctx& c) const override {
    do {
      Tick(c, loc);
      Flow f = RunBlock(body, c);
      if (f == Flow::kExit) break;
      if (f == Flow::kReturn) return f;
    } while (!cond->B(c));
    return Flow::kNext;
  }
  bool MayJump() const override { return st::MayJump(body); }  // RETURN passes through
  ExprUP cond;
  Block body;
};
struct JumpNode : StmtNode {
  explicit JumpNode(Flow f_) : f(f_) {}
  Flow Exec(Ctx&) const override { return f; }
  bool MayJump() const override { return true; }
  Flow f;
};

/// Calls a FUNCTION_BLOCK instance: inputs stored into the instance, body run with self = the
/// instance, outputs copied out.
struct FbCallNode : StmtNode {
  struct ConstInput {  // an input given as a constant: copied, no node evaluated
    uint32_t off;
    uint32_t size;
    uint64_t bits;
  };
  /// Constant inputs merged per 8-byte word of the instance: w = (w & keep) | bits.
  struct ConstWord {
    uint32_t off;
    uint64_t keep;
    uint64_t bits;
  };
  /// Moves the constant inputs that fit in an 8-byte word inside the instance into `words`.
  void PackConsts(uint32_t inst_size) {
    std::vector<ConstInput> rest;
    std::vector<uint32_t> starts;
    std::vector<std::array<uint8_t, 16>> bytes;  // per word: keep[8], bits[8]
    for (const ConstInput& k : consts) {
      const uint32_t start = k.off & ~7u;
      if (start + 8 > inst_size || k.off - start + k.size > 8) {
        rest.push_back(k);
        continue;
      }
      size_t i = 0;
      while (i < starts.size() && starts[i] != start) ++i;
      if (i == starts.size()) {
        starts.push_back(start);
        std::array<uint8_t, 16> b{};
        std::fill(b.begin(), b.begin() + 8, uint8_t{0xff});
        bytes.push_back(b);
      }
      uint8_t kb[8];
      std::memcpy(kb, &k.bits, 8);
      for (uint32_t j = 0; j < k.size; ++j) {
        bytes[i][k.off - start + j] = 0;
        bytes[i][8 + k.off - start + j] = kb[j];
      }
    }
    for (size_t i = 0; i < starts.size(); ++i) {
      ConstWord w{starts[i], 0, 0};
      std::memcpy(&w.keep, bytes[i].data(), 8);
      std::memcpy(&w.bits, bytes[i].data() + 8, 8);
      words.push_back(w);
    }
    consts = std::move(rest);
  }
  Flow Exec(Ctx& c) const override {
    uint8_t* p = inst->Addr(c);
    for (const ConstWord& w : words) {
      uint64_t v;
      std::memcpy(&v, p + w.off, 8);
      v = (v & w.keep) | w.bits;
      std::memcpy(p + w.off, &v, 8);
    }
    for (const ConstInput& k : consts) {
      switch (k.size) {  // fixed-size copies compile to single moves
        case 1:
          std::memcpy(p + k.off, &k.bits, 1);
          break;
        case 2:
          std::memcpy(p + k.off, &k.bits, 2);
          break;
        case 4:
          std::memcpy(p + k.off, &k.bits, 4);
          break;
        default:
          std::memcpy(p + k.off, &k.bits, 8);
          break;
      }
    }
    uint8_t* saved_fbp = c.fbp;
    c.fbp = p;
    RunStraight(inputs, c);  // stores and VAR_IN_OUT bindings: never jump
    uint8_t* saved_self = c.self;
    c.self = p;
    code->Run(c);
    c.self = saved_self;
    c.fbp = p;
    RunStraight(outputs, c);
    c.fbp = saved_fbp;
    return Continue(c);
  }
  bool Chains() const override { return true; }
  AddrUP inst;
  std::vector<ConstWord> words;
  std::vector<ConstInput> consts;
  Block inputs, outputs;
  const FbCode* code = nullptr;
};

struct FuncInvoke {
  const FuncCode* f = nullptr;
  Block args, outs;
  bool via_scratch = false;
  uint32_t scratch_off = 0;
  void Run(Ctx& c) const {
    uint8_t* frame = c.mem + f->frame_off;
    const uint8_t* tmpl = f->frame->defaults.data();
    if (via_scratch) {
      std::memcpy(c.mem + scratch_off, tmpl, f->inputs_size);
      RunBlock(args, c);
      std::memcpy(frame, tmpl, f->frame->size);
      std::memcpy(frame, c.mem + scratch_off, f->inputs_size);
    } else {
      std::memcpy(frame, tmpl, f->frame->size);
      RunBlock(args, c);
    }
    RunBlock(f->body, c);
    RunBlock(outs, c);
  }
};
template <class T, class V>
struct FuncCallNode : ExprOf<V, FuncCallNode<T, V>> {
  V Eval(Ctx& c) const {
    call.Run(c);
    return ToEval<T, V>(Ld<T>(c.mem + call.f->ret_off));
  }
  FuncInvoke call;
};
struct FuncCallStmt : StmtNode {
  Flow Exec(Ctx& c) const override {
    call.Run(c);
    return Flow::kNext;
  }
  FuncInvoke call;
};
/// Evaluates an expression for its side effects (a function call used as a statement).
struct EvalStmt : StmtNode {
  Flow Exec(Ctx& c) const override {
    switch (kind) {
      case 0:
        e->B(c);
        break;
      case 1:
        e->I(c);
        break;
      case 2:
        e->F(c);
        break;
      default:
        e->D(c);
        break;
    }
    return Flow::kNext;
  }
  ExprUP e;
  int kind = 0;
};

}  // namespace hils::plc::st
