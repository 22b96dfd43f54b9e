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

class DaeContext;

// The compiled model (Drake's System): tapes, patterns and the relations' structure. Immutable
// once built, so one CompiledDae serves any number of runs at once, each with its own DaeContext.
class CompiledDae {
 public:
  CompiledDae(FlatSystem& sys, const DaeLayout& layout);
  ~CompiledDae();

  const FlatSystem& system() const { return sys_; }
  const DaeLayout& layout() const { return layout_; }
  std::size_t size() const { return n_; }
  std::size_t states() const { return n_states_; }
  const SparsePattern& jacobian_pattern() const { return pattern_; }

  // Initialization: constraints from index reduction, g(t, y, y') = 0 at t0, with their Jacobians
  // with respect to y and y' (dense rows: few constraints, few entries each).
  std::size_t constraint_count() const { return constraint_count_; }
  struct Entry {
    int row;
    int col;
    bool wrt_yp;  // derivative with respect to y'[col] (else y[col])
  };
  const std::vector<Entry>& constraint_jacobian_entries() const { return constraint_entries_; }
  // dF/dy and dF/dy' separately (initialization needs them apart), entries as for constraints.
  const std::vector<Entry>& residual_jacobian_entries() const { return residual_entries_; }

  // --- parameters ---
  // The free parameters (FlatSystem::parameters that are not derived), in that order: every tape
  // reads them, so a run sets new values without a rebuild (DaeContext::set_parameter).
  std::size_t parameter_count() const { return parameter_index_.size(); }
  const FlatParameter& parameter(std::size_t k) const { return sys_.parameters[parameter_index_[k]]; }
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t find_parameter(const std::string& name) const;  // npos if no free parameter has that name

  // --- hybrid behaviour ---
  std::size_t relation_count() const { return relations_.size(); }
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

 private:
  friend class DaeContext;
  std::vector<Entry> partials(const std::vector<ExprId>& exprs, std::vector<ExprId>& out);
  std::vector<ExprId> freeze(const std::vector<ExprId>& exprs);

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
  std::vector<VarId> inputs_;  // y vars, state y' vars, cj, event state, parameters
  VarId cj_ = kNoVar;
  SparsePattern pattern_;
  // The tapes, one per kind of evaluation (DaeContext keeps a workspace for each).
  enum TapeKind { kResidual, kJacobian, kConstraint, kConstraintJacobian, kResidualJacobian, kCrossing, kUpdate,
                  kSlope, kTapeKinds };
  std::unique_ptr<Tape> tapes_[kTapeKinds];
  std::vector<Entry> constraint_entries_, residual_entries_;
};

// One run of a compiled model (Drake's Context): the tape inputs that change during a run (the
// event state, initial(), the parameters' values), the start values, and a workspace per tape.
// Each thread runs its own context; the CompiledDae they share is only read.
class DaeContext {
 public:
  // Parameters at the values the model was built with, start values as declared.
  explicit DaeContext(const CompiledDae& dae);

  const CompiledDae& model() const { return *dae_; }
  // The compiled model's shape, as the solvers ask for it.
  std::size_t size() const { return dae_->size(); }
  std::size_t states() const { return dae_->states(); }
  const SparsePattern& jacobian_pattern() const { return dae_->jacobian_pattern(); }
  std::size_t constraint_count() const { return dae_->constraint_count(); }
  const std::vector<CompiledDae::Entry>& constraint_jacobian_entries() const { return dae_->constraint_jacobian_entries(); }
  const std::vector<CompiledDae::Entry>& residual_jacobian_entries() const { return dae_->residual_jacobian_entries(); }
  std::size_t relation_count() const { return dae_->relation_count(); }
  bool relation_holds(std::size_t k, double crossing) const { return dae_->relation_holds(k, crossing); }
  Op relation_op(std::size_t k) const { return dae_->relation_op(k); }
  ExprId relation_expression(std::size_t k) const { return dae_->relation_expression(k); }
  bool is_time_event(std::size_t k) const { return dae_->is_time_event(k); }
  bool only_in_discrete_updates(std::size_t k) const { return dae_->only_in_discrete_updates(k); }

  // --- values of this run ---
  double parameter_value(std::size_t k) const { return packed_[dae_->parameter_offset_ + k]; }
  // Throws InputError for a structural parameter (its value was folded in: it needs a rebuild).
  void set_parameter(std::size_t k, double value);
  double start(VarId v) const { return start_[v]; }
  void set_start(VarId v, double value) { start_[v] = value; }

  // --- evaluation ---
  void residual(double t, const double* y, const double* yp, double* r) const;
  // Values of dF/dy + cj*dF/dy' in the order of jacobian_pattern().
  void jacobian(double t, const double* y, const double* yp, double cj, double* values) const;
  void constraints(double t, const double* y, const double* yp, double* g) const;
  void constraint_jacobian(double t, const double* y, const double* yp, double* values) const;
  void residual_jacobian(double t, const double* y, const double* yp, double* values) const;
  // Crossing functions g_k = a - b of the relations, for the root finder.
  void crossings(double t, const double* y, const double* yp, double* g) const;
  // dg_k/dt of the time-event relations (0 for the others), constant between events.
  void crossing_slopes(double t, const double* y, const double* yp, double* slopes) const;
  // New values of the discrete variables from the current state (one pass of event iteration).
  void discrete_update(double t, const double* y, const double* yp, double* values) const;

  // The event state every evaluation reads: discrete variables (layout order), their pre()
  // values, and the value (0/1) of each relation, all held between events. Writable views.
  std::span<double> discrete_state();
  std::span<double> pre_state();
  std::span<double> relation_state();
  std::span<const double> relation_state() const;
  void set_initial(bool initial);  // the value of initial()

  // Named outputs: any flat variable (by id) as a function of (t, y, y') in this run.
  class Outputs {
   public:
    void evaluate(double t, const double* y, const double* yp, double* out) const;
    std::size_t size() const { return count_; }

   private:
    friend class DaeContext;
    const DaeContext* context_ = nullptr;
    std::unique_ptr<Tape> tape_;
    mutable std::vector<double> workspace_;
    std::size_t count_ = 0;
    mutable std::uint64_t bound_epoch_ = 0;  // the parameters' epoch its workspace was bound at
  };
  Outputs outputs(const std::vector<VarId>& vars) const;

 private:
  // Lays out y, the state part of y' and cj in the tape input vector; returns it.
  const double* pack(const double* y, const double* yp, double cj) const;
  void evaluate(CompiledDae::TapeKind kind, double t, const double* y, const double* yp, double cj, double* out) const;
  void bind_parameters();  // every workspace recomputes what depends on parameters alone

  const CompiledDae* dae_;
  mutable std::vector<double> packed_;
  mutable std::vector<std::vector<double>> workspaces_;  // per CompiledDae::TapeKind
  std::vector<double> start_;                              // per flat variable
  std::uint64_t parameter_epoch_ = 1;                      // counts bind_parameters()
};

}  // namespace lever
