// The fast evaluator of a fixed set of expressions: residuals and Jacobians inside the solver.
//
// Construction flattens the nodes reachable from the outputs into straight-line code over a
// workspace of doubles (one slot per node, in id order, which is topological). Constants are
// stored in their slots once; each evaluation copies the inputs in and runs the instructions.
// Inputs that hold still for a whole run (parameters) are static: what depends on them alone is
// computed once by bind(), not at every evaluation.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/expr.hpp"

namespace lever {

class Table1D;  // core/table.hpp
class Table2D;  // core/table2d.hpp

class Tape {
 public:
  // inputs: the VarIds whose values are supplied at each evaluation (in this order); `time` is separate.
  // outputs: the expressions to compute. Throws std::invalid_argument naming the VarId if an output
  // depends on a Var that is not among inputs (or an input is listed twice, or a table is missing).
  // tables[i] is the table for Table node aux i, tables2[i] for Table2 node aux i (either may be
  // empty if no such tables are used).
  // Inputs from index first_static on are static.
  Tape(const ExprPool& pool, const std::vector<VarId>& inputs, const std::vector<ExprId>& outputs,
       std::vector<const Table1D*> tables = {}, std::vector<const Table2D*> tables2 = {},
       std::size_t first_static = static_cast<std::size_t>(-1));

  // A workspace for evaluate(): constants in place. One per concurrent user.
  std::vector<double> new_workspace() const { return initial_workspace_; }
  // Computes what depends on the static inputs alone; again whenever one of them changes.
  void bind(double* workspace, const double* in) const;
  // Computes all outputs. in has inputs.size() values (the static ones are read by bind only).
  void evaluate(double* workspace, double t, const double* in, double* out) const;
  // The same on the tape's own workspace: not thread-safe.
  void bind(const double* in) const { bind(workspace_.data(), in); }
  void evaluate(double t, const double* in, double* out) const { evaluate(workspace_.data(), t, in, out); }
  std::size_t instruction_count() const { return code_.size() + static_code_.size(); }
  std::size_t static_instruction_count() const { return static_code_.size(); }

 private:
  struct Instruction {
    Op op;
    Fn fn;
    std::uint8_t order;  // Table: derivative order; Table2: partial derivative bits
    std::uint32_t table;         // Table: index into tables_; Table2: into tables2_
    std::uint32_t dst, a, b, c;  // workspace slots
  };
  static constexpr std::uint32_t kNoSlot = UINT32_MAX;

  void run(const std::vector<Instruction>& code, double* w) const;

  std::vector<Instruction> code_, static_code_;
  std::vector<std::pair<std::size_t, std::uint32_t>> input_slots_, static_input_slots_;  // (index into `in`, slot)
  std::vector<std::uint32_t> output_slots_;
  std::uint32_t time_slot_ = kNoSlot;
  std::vector<const Table1D*> tables_;
  std::vector<const Table2D*> tables2_;
  std::vector<double> initial_workspace_;
  mutable std::vector<double> workspace_;
};

}  // namespace lever
