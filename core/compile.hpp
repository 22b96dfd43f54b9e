// Compilation: the analysed DAE as evaluation tapes for the residual, its sparse Jacobian
// (analytic, dF/dy + cj*dF/dy'), the initialization constraints and the named outputs.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/flat_system.hpp"
#include "core/structure.hpp"
#include "core/tape.hpp"

namespace lever {

// A sparse matrix pattern in compressed-column form.
struct SparsePattern {
  int rows = 0, cols = 0;
  std::vector<int> col_start;  // size cols + 1
  std::vector<int> row;        // size nnz
  std::size_t nnz() const { return row.size(); }
};

class CompiledDae {
 public:
  CompiledDae(FlatSystem& sys, const DaeLayout& layout);

  std::size_t size() const { return n_; }
  std::size_t states() const { return n_states_; }
  const SparsePattern& jacobian_pattern() const { return pattern_; }

  void residual(double t, const double* y, const double* yp, double* r) const;
  // Values of dF/dy + cj*dF/dy' in the order of jacobian_pattern().
  void jacobian(double t, const double* y, const double* yp, double cj, double* values) const;

  // Initialization: constraints from index reduction, g(t, y, y') = 0 at t0, with their Jacobians
  // with respect to y and y' (dense rows: few constraints, few entries each).
  std::size_t constraint_count() const { return constraint_count_; }
  void constraints(double t, const double* y, const double* yp, double* g) const;
  struct Entry {
    int row;
    int col;
    bool wrt_yp;  // derivative with respect to y'[col] (else y[col])
  };
  const std::vector<Entry>& constraint_jacobian_entries() const { return constraint_entries_; }
  void constraint_jacobian(double t, const double* y, const double* yp, double* values) const;
  // dF/dy and dF/dy' separately (initialization needs them apart), entries as for constraints.
  const std::vector<Entry>& residual_jacobian_entries() const { return residual_entries_; }
  void residual_jacobian(double t, const double* y, const double* yp, double* values) const;

  // Named outputs: any flat variable (by id) as a function of (t, y, y').
  class Outputs {
   public:
    void evaluate(double t, const double* y, const double* yp, double* out) const;
    std::size_t size() const { return count_; }

   private:
    friend class CompiledDae;
    const CompiledDae* dae_ = nullptr;
    std::unique_ptr<Tape> tape_;
    std::size_t count_ = 0;
  };
  Outputs outputs(const std::vector<VarId>& vars) const;

 private:
  // Lays out y, the state part of y' and cj as one tape input vector.
  const double* pack(const double* y, const double* yp, double cj) const;
  std::vector<Entry> partials(const std::vector<ExprId>& exprs, std::vector<ExprId>& out);

  FlatSystem& sys_;
  const DaeLayout& layout_;
  std::size_t n_ = 0, n_states_ = 0, constraint_count_ = 0;
  std::vector<VarId> inputs_;  // y vars, state y' vars, cj
  VarId cj_ = kNoVar;
  SparsePattern pattern_;
  std::unique_ptr<Tape> residual_tape_, jacobian_tape_, constraint_tape_, constraint_jac_tape_, residual_jac_tape_;
  std::vector<Entry> constraint_entries_, residual_entries_;
  mutable std::vector<double> packed_;
};

}  // namespace lever
