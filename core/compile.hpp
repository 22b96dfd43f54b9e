// Compilation: the analysed DAE as evaluation tapes for the residual, its sparse Jacobian
// (analytic, dF/dy + cj*dF/dy'), the initialization constraints and the named outputs.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <unordered_map>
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
    mutable std::uint64_t bound_epoch_ = 0;  // the parameters' epoch its tape was bound at
  };
  Outputs outputs(const std::vector<VarId>& vars) const;

  // --- parameters ---
  // The free parameters (FlatSystem::parameters that are not derived), in declaration order: every
  // tape reads them, so a new value takes effect without a rebuild. Setting a structural one is
  // refused (its value was folded in).
  std::size_t parameter_count() const { return parameter_index_.size(); }
  const FlatParameter& parameter(std::size_t k) const { return sys_.parameters[parameter_index_[k]]; }
  std::size_t find_parameter(const std::string& name) const;  // npos if no free parameter has that name
  double parameter_value(std::size_t k) const { return packed_[parameter_offset_ + k]; }
  void set_parameter(std::size_t k, double value);

  // --- hybrid behaviour ---
  // The event state every evaluation reads: discrete variables (layout order), their pre()
  // values, and the value (0/1) of each relation, all held between events. Writable views.
  std::span<double> discrete_state();
  std::span<double> pre_state();
  std::span<double> relation_state();
  std::span<const double> relation_state() const;
  void set_initial(bool initial);  // the value of initial()
  std::size_t relation_count() const { return relations_.size(); }
  // Crossing functions g_k = a - b of the relations, for the root finder.
  void crossings(double t, const double* y, const double* yp, double* g) const;
  // Whether relation k holds for a crossing value g (ties resolved by the caller at a root).
  bool relation_holds(std::size_t k, double crossing) const;
  Op relation_op(std::size_t k) const { return relations_[k].op; }
  // The printed relation, for messages (e.g. chattering).
  ExprId relation_expression(std::size_t k) const { return relations_[k].node; }
  // Relation k's crossing function is affine in time between events, reading no continuous
  // unknown (time < 2, a ramp's end, a pulse's next edge): a time event, whose instant is
  // computed rather than searched for, so no step can jump over it.
  bool is_time_event(std::size_t k) const { return relations_[k].has_time_slope; }
  // Relation k can change between events (it reads time or a continuous unknown) and is read by
  // discrete updates only: no residual, constraint, crossing function or named result depends
  // on it, so between events it matters only if some discrete update depends on it in the
  // present mode (EventHandler masks it otherwise).
  bool only_in_discrete_updates(std::size_t k) const { return relations_[k].only_discrete; }
  // The relations discrete variable d's update reads (indices, ascending).
  // dg_k/dt of the time-event relations (0 for the others), constant between events.
  void crossing_slopes(double t, const double* y, const double* yp, double* slopes) const;
  // New values of the discrete variables from the current state (one pass of event iteration).
  void discrete_update(double t, const double* y, const double* yp, double* values) const;

 private:
  // Lays out y, the state part of y' and cj as one tape input vector.
  const double* pack(const double* y, const double* yp, double cj) const;
  std::vector<Entry> partials(const std::vector<ExprId>& exprs, std::vector<ExprId>& out);
  std::vector<ExprId> freeze(const std::vector<ExprId>& exprs);
  void bind_parameters();  // every tape recomputes what depends on parameters alone
  std::uint64_t parameter_epoch_ = 0;  // counts bind_parameters()

  struct Relation {
    Op op;
    ExprId crossing;  // a - b
    VarId var;        // the held value
    ExprId node;      // the relation as written (with frozen operands)
    bool has_time_slope = false;  // g is affine in time and reads no continuous unknown
    bool only_discrete = false;   // read by discrete updates alone
    ExprId time_slope = 0;        // then its dg/dt
  };
  void find_time_events();
  void find_discrete_only_relations(const std::vector<ExprId>& residuals, const std::vector<ExprId>& constraints);
  std::vector<Relation> relations_;
  std::unordered_map<ExprId, std::size_t> relation_of_node_;
  std::vector<ExprId> frozen_value_of_;
  std::size_t event_state_offset_ = 0, initial_slot_ = 0, parameter_offset_ = 0;
  std::vector<std::size_t> parameter_index_;  // free parameter k -> index in sys_.parameters

  FlatSystem& sys_;
  const DaeLayout& layout_;
  std::size_t n_ = 0, n_states_ = 0, constraint_count_ = 0;
  std::vector<VarId> inputs_;  // y vars, state y' vars, cj
  VarId cj_ = kNoVar;
  SparsePattern pattern_;
  std::unique_ptr<Tape> residual_tape_, jacobian_tape_, constraint_tape_, constraint_jac_tape_, residual_jac_tape_,
      crossing_tape_, update_tape_, slope_tape_;
  std::vector<Entry> constraint_entries_, residual_entries_;
  mutable std::vector<double> packed_;
};

}  // namespace lever
