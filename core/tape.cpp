// Tape: flattening of an expression DAG into slot-addressed instructions, and their execution.
#include "core/tape.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/table.hpp"
#include "core/table2d.hpp"

namespace lever {
namespace {

// reachable[e]: node e is needed by some output. Children have smaller ids than parents, so one
// sweep downwards from the largest output marks everything.
std::vector<bool> reachable_from(const ExprPool& pool, const std::vector<ExprId>& outputs) {
  ExprId top = 0;
  for (ExprId e : outputs) {
    if (e >= pool.size())
      throw std::invalid_argument("Tape: output expression " + std::to_string(e) + " is not in the pool");
    top = std::max(top, e);
  }
  std::vector<bool> reachable(outputs.empty() ? 0 : top + 1, false);
  for (ExprId e : outputs) reachable[e] = true;
  for (ExprId e = static_cast<ExprId>(reachable.size()); e-- > 0;) {
    if (!reachable[e]) continue;
    ExprId kids[3];
    for (int i = pool.children(e, kids) - 1; i >= 0; --i) reachable[kids[i]] = true;
  }
  return reachable;
}

}  // namespace

Tape::Tape(const ExprPool& pool, const std::vector<VarId>& inputs, const std::vector<ExprId>& outputs,
           std::vector<const Table1D*> tables, std::vector<const Table2D*> tables2, std::size_t first_static)
    : tables_(std::move(tables)), tables2_(std::move(tables2)) {
  std::unordered_map<VarId, std::size_t> input_index;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    if (!input_index.emplace(inputs[i], i).second)
      throw std::invalid_argument("Tape: variable " + std::to_string(inputs[i]) + " is listed twice among the inputs");

  const std::vector<bool> reachable = reachable_from(pool, outputs);

  // Upwards in id order (topological): assign slots and emit instructions.
  std::vector<std::uint32_t> slot(reachable.size(), kNoSlot);
  // Static: reads a static input, and nothing but static inputs and constants.
  enum class Kind : std::uint8_t { Constant, Static, Dynamic };
  std::vector<Kind> kind(reachable.size(), Kind::Dynamic);
  std::vector<double>& workspace = initial_workspace_;
  for (ExprId e = 0; e < reachable.size(); ++e) {
    if (!reachable[e]) continue;
    const Node& n = pool.node(e);
    const auto s = static_cast<std::uint32_t>(workspace.size());
    slot[e] = s;
    workspace.push_back(n.op == Op::Const ? n.value : 0.0);
    switch (n.op) {
      case Op::Const: kind[e] = Kind::Constant; break;
      case Op::Time: time_slot_ = s; break;
      case Op::Var: {
        auto found = input_index.find(n.aux);
        if (found == input_index.end())
          throw std::invalid_argument("Tape: the outputs depend on variable " + std::to_string(n.aux) +
                                      ", which is not among the inputs");
        const bool is_static = found->second >= first_static;
        kind[e] = is_static ? Kind::Static : Kind::Dynamic;
        (is_static ? static_input_slots_ : input_slots_).emplace_back(found->second, s);
        break;
      }
      default: {
        if (n.op == Op::Table && (n.aux >= tables_.size() || tables_[n.aux] == nullptr))
          throw std::invalid_argument("Tape: the outputs use table " + std::to_string(n.aux) +
                                      ", but no table was given for it");
        if (n.op == Op::Table2 && (n.aux >= tables2_.size() || tables2_[n.aux] == nullptr))
          throw std::invalid_argument("Tape: the outputs use 2-D table " + std::to_string(n.aux) +
                                      ", but no 2-D table was given for it");
        ExprId kids[3];
        const int count = pool.children(e, kids);
        // Unused operands point at the first one, so every read stays inside the workspace.
        const auto operand = [&](int i) { return slot[kids[i < count ? i : 0]]; };
        bool any_static = false, all_fixed = true;
        for (int i = 0; i < count; ++i) {
          any_static = any_static || kind[kids[i]] == Kind::Static;
          all_fixed = all_fixed && kind[kids[i]] != Kind::Dynamic;
        }
        const bool is_static = any_static && all_fixed;
        if (is_static) kind[e] = Kind::Static;
        (is_static ? static_code_ : code_).push_back({n.op, n.fn, n.order, n.aux, s, operand(0), operand(1), operand(2)});
      }
    }
  }
  for (ExprId e : outputs) output_slots_.push_back(slot[e]);
  workspace_ = initial_workspace_;
}

void Tape::bind(double* w, const double* in) const {
  for (const auto& [index, s] : static_input_slots_) w[s] = in[index];
  run(static_code_, w);
}

void Tape::evaluate(double* w, double t, const double* in, double* out) const {
  for (const auto& [index, s] : input_slots_) w[s] = in[index];
  if (time_slot_ != kNoSlot) w[time_slot_] = t;
  run(code_, w);
  for (std::size_t k = 0; k < output_slots_.size(); ++k) out[k] = w[output_slots_[k]];
}

void Tape::run(const std::vector<Instruction>& code, double* w) const {
  for (const Instruction& i : code) {
    // The commonest operations inline; the rest share apply_op with the reference evaluator.
    switch (i.op) {
      case Op::Add: w[i.dst] = w[i.a] + w[i.b]; break;
      case Op::Sub: w[i.dst] = w[i.a] - w[i.b]; break;
      case Op::Mul: w[i.dst] = w[i.a] * w[i.b]; break;
      case Op::Div: w[i.dst] = w[i.a] / w[i.b]; break;
      case Op::Neg: w[i.dst] = -w[i.a]; break;
      // Both branches were computed; a select (not arithmetic blending) keeps a NaN or inf in the
      // branch not taken from leaking into the result.
      // An unknown (NaN) condition leaves the result unknown unless both branches agree.
      case Op::If: {
        const double c = w[i.a];
        w[i.dst] = c != c ? (w[i.b] == w[i.c] ? w[i.b] : c) : c != 0.0 ? w[i.b] : w[i.c];
        break;
      }
      case Op::Table: w[i.dst] = tables_[i.table]->evaluate(w[i.a], i.order); break;
      case Op::Table2: w[i.dst] = tables2_[i.table]->evaluate(w[i.a], w[i.b], i.order); break;
      default: w[i.dst] = apply_op(i.op, i.fn, w[i.a], w[i.b]); break;
    }
  }
}

}  // namespace lever
