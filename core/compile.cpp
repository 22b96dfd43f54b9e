#include "core/compile.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <unordered_map>

namespace lever {

CompiledDae::CompiledDae(FlatSystem& sys, const DaeLayout& layout)
    : sys_(sys), layout_(layout), n_(layout.size()), n_states_(layout.n_states) {
  FlatVariable cj;
  cj.name = "$cj";
  cj_ = sys_.add_variable(std::move(cj));
  ExprPool& pool = sys_.pool;
  const std::vector<ExprId> residuals = freeze(layout.residuals);
  const std::vector<ExprId> constraints = freeze(layout.constraints);
  const std::vector<ExprId> updates = freeze(layout.discrete_updates);
  frozen_value_of_ = freeze(layout.value_of);

  // Inputs: y, the states' y', cj, then the event state (discrete values, pre() values, relations).
  inputs_ = layout.y_vars;
  inputs_.insert(inputs_.end(), layout.yp_vars.begin(), layout.yp_vars.end());
  inputs_.push_back(cj_);
  event_state_offset_ = inputs_.size();
  inputs_.insert(inputs_.end(), layout.discrete_vars.begin(), layout.discrete_vars.end());
  inputs_.insert(inputs_.end(), layout.pre_vars.begin(), layout.pre_vars.end());
  initial_slot_ = inputs_.size();
  if (sys_.initial == kNoVar) {  // keeps the layout fixed: a slot nobody reads
    FlatVariable unused;
    unused.name = "$initial";
    unused.input = true;
    sys_.initial = sys_.add_variable(std::move(unused));
  }
  inputs_.push_back(sys_.initial);
  find_time_events();
  find_discrete_only_relations(residuals, constraints);
  std::vector<ExprId> crossings, slopes;
  for (const Relation& r : relations_) {
    slopes.push_back(r.has_time_slope ? r.time_slope : pool.zero());
    inputs_.push_back(r.var);
    crossings.push_back(r.crossing);
  }
  parameter_offset_ = inputs_.size();
  for (std::size_t i = 0; i < sys_.parameters.size(); ++i) {
    if (sys_.parameters[i].derived) continue;
    parameter_index_.push_back(i);
    inputs_.push_back(sys_.parameters[i].var);
  }
  const auto tables = sys_.table_pointers();
  const auto tables2 = sys_.table2_pointers();

  const auto tape = [&](const std::vector<ExprId>& outputs) {
    return std::make_unique<Tape>(pool, inputs_, outputs, tables, tables2, parameter_offset_);
  };
  tapes_[kResidual] = tape(residuals);
  tapes_[kCrossing] = tape(crossings);
  tapes_[kUpdate] = tape(updates);
  tapes_[kSlope] = tape(slopes);

  // Jacobian entries dF_i/dy_j + cj*dF_i/dy'_j, sorted into compressed columns.
  std::vector<ExprId> partial_exprs;
  residual_entries_ = partials(residuals, partial_exprs);
  std::map<std::pair<int, int>, ExprId> combined;  // (col, row) -> expression
  for (std::size_t k = 0; k < residual_entries_.size(); ++k) {
    const Entry& e = residual_entries_[k];
    ExprId term = e.wrt_yp ? pool.mul(pool.variable(cj_), partial_exprs[k]) : partial_exprs[k];
    auto [it, inserted] = combined.emplace(std::make_pair(e.col, e.row), term);
    if (!inserted) it->second = pool.add(it->second, term);
  }
  pattern_.rows = pattern_.cols = static_cast<int>(n_);
  pattern_.col_start.assign(n_ + 1, 0);
  std::vector<ExprId> jac_exprs;
  for (const auto& [key, expr] : combined) {
    ++pattern_.col_start[key.first + 1];
    pattern_.row.push_back(key.second);
    jac_exprs.push_back(expr);
  }
  for (std::size_t c = 0; c < n_; ++c) pattern_.col_start[c + 1] += pattern_.col_start[c];
  tapes_[kJacobian] = tape(jac_exprs);
  tapes_[kResidualJacobian] = tape(partial_exprs);

  constraint_count_ = constraints.size();
  tapes_[kConstraint] = tape(constraints);
  std::vector<ExprId> constraint_partials;
  constraint_entries_ = partials(constraints, constraint_partials);
  tapes_[kConstraintJacobian] = tape(constraint_partials);
}

CompiledDae::~CompiledDae() = default;

// Every relation (a < b, ...) is replaced by an input holding its value since the last event, and
// gets the crossing function a - b for IDA's root finder (DESIGN.md, hybrid behaviour).
std::vector<ExprId> CompiledDae::freeze(const std::vector<ExprId>& exprs) {
  ExprPool& pool = sys_.pool;
  std::vector<ExprId> out;
  out.reserve(exprs.size());
  for (ExprId e : exprs) {
    out.push_back(pool.map_relations(e, [&](ExprId rel) -> std::optional<ExprId> {
      if (auto it = relation_of_node_.find(rel); it != relation_of_node_.end()) return pool.variable(relations_[it->second].var);
      const Node& n = pool.node(rel);
      FlatVariable v;
      v.name = "$relation" + std::to_string(relations_.size());
      v.discrete = true;
      const VarId var = sys_.add_variable(std::move(v));
      relation_of_node_[rel] = relations_.size();
      relations_.push_back({n.op, pool.sub(n.a, n.b), var, rel});
      return pool.variable(var);
    }));
  }
  return out;
}

namespace {

// sign, floor and ceil are piecewise constant: their derivative 0 hides the jumps, so a crossing
// function containing one is not affine in time even when its derivative looks constant.
bool has_hidden_jumps(const ExprPool& pool, ExprId root) {
  std::vector<ExprId> stack{root};
  std::set<ExprId> seen;
  while (!stack.empty()) {
    const ExprId e = stack.back();
    stack.pop_back();
    if (!seen.insert(e).second) continue;
    const Node& n = pool.node(e);
    if (n.op == Op::Call1 && (n.fn == Fn::Sign || n.fn == Fn::Floor || n.fn == Fn::Ceil)) return true;
    ExprId children[3];
    const int count = pool.children(e, children);
    stack.insert(stack.end(), children, children + count);
  }
  return false;
}

}  // namespace

void CompiledDae::find_discrete_only_relations(const std::vector<ExprId>& residuals,
                                               const std::vector<ExprId>& constraints) {
  ExprPool& pool = sys_.pool;
  std::set<VarId> read;
  const auto collect = [&](const std::vector<ExprId>& exprs) {
    for (ExprId e : exprs)
      for (VarId v : pool.variables(e)) read.insert(v);
  };
  collect(residuals);
  collect(constraints);
  collect(frozen_value_of_);
  for (const Relation& r : relations_)
    for (VarId v : pool.variables(r.crossing)) read.insert(v);
  std::set<VarId> continuous(layout_.y_vars.begin(), layout_.y_vars.end());
  continuous.insert(layout_.yp_vars.begin(), layout_.yp_vars.end());
  for (Relation& r : relations_) {
    const std::vector<VarId> vars = pool.variables(r.crossing);
    // pre(mode) == 0 reads event state only: it cannot change before the next event.
    const bool can_cross = pool.depends_on_time(r.crossing) ||
                           std::any_of(vars.begin(), vars.end(), [&](VarId v) { return continuous.count(v) > 0; });
    r.only_discrete = can_cross && !read.count(r.var);
  }
}

void CompiledDae::find_time_events() {
  ExprPool& pool = sys_.pool;
  std::set<VarId> continuous(layout_.y_vars.begin(), layout_.y_vars.end());
  continuous.insert(layout_.yp_vars.begin(), layout_.yp_vars.end());
  const auto held = [&](VarId) { return pool.zero(); };  // everything but time is constant between events
  for (Relation& r : relations_) {
    if (r.op == Op::Eq || r.op == Op::Ne) continue;  // an equality of times is left to the root finder
    const std::vector<VarId> vars = pool.variables(r.crossing);
    if (std::any_of(vars.begin(), vars.end(), [&](VarId v) { return continuous.count(v) > 0; })) continue;
    if (!pool.depends_on_time(r.crossing) || has_hidden_jumps(pool, r.crossing)) continue;
    const ExprId slope = pool.time_derivative(r.crossing, held);
    if (pool.depends_on_time(slope)) continue;
    r.has_time_slope = true;
    r.time_slope = slope;
  }
}

std::vector<CompiledDae::Entry> CompiledDae::partials(const std::vector<ExprId>& exprs, std::vector<ExprId>& out) {
  std::map<VarId, std::pair<int, bool>> slot;  // input variable -> (index, is y')
  for (std::size_t i = 0; i < n_; ++i) slot[layout_.y_vars[i]] = {static_cast<int>(i), false};
  for (std::size_t i = 0; i < n_states_; ++i) slot[layout_.yp_vars[i]] = {static_cast<int>(i), true};
  std::vector<Entry> entries;
  for (std::size_t r = 0; r < exprs.size(); ++r) {
    for (VarId v : sys_.pool.variables(exprs[r])) {
      auto it = slot.find(v);
      if (it == slot.end()) continue;
      const ExprId d = sys_.pool.derivative(exprs[r], v);
      if (sys_.pool.is_constant(d, 0.0)) continue;
      entries.push_back({static_cast<int>(r), it->second.first, it->second.second});
      out.push_back(d);
    }
  }
  return entries;
}

std::size_t CompiledDae::find_parameter(const std::string& name) const {
  for (std::size_t k = 0; k < parameter_index_.size(); ++k)
    if (parameter(k).name == name) return k;
  return npos;
}

bool CompiledDae::relation_holds(std::size_t k, double crossing) const {
  switch (relations_[k].op) {
    case Op::Lt: return crossing < 0;
    case Op::Le: return crossing <= 0;
    case Op::Gt: return crossing > 0;
    case Op::Ge: return crossing >= 0;
    case Op::Eq: return crossing == 0;
    default: return crossing != 0;
  }
}

// --- DaeContext ---

DaeContext::DaeContext(const CompiledDae& dae) : dae_(&dae), packed_(dae.inputs_.size(), 0.0) {
  for (std::size_t k = 0; k < dae.parameter_count(); ++k) packed_[dae.parameter_offset_ + k] = dae.parameter(k).value;
  for (const auto& tape : dae.tapes_) workspaces_.push_back(tape->new_workspace());
  start_.reserve(dae.sys_.variables.size());
  for (const FlatVariable& v : dae.sys_.variables) start_.push_back(v.start);
  bind_parameters();
}

void DaeContext::set_parameter(std::size_t k, double value) {
  const FlatParameter& p = dae_->parameter(k);
  if (!p.tunable)
    throw InputError("parameter '" + p.name + "' is structural (" + p.structural_reason + "): changing it needs a rebuild");
  packed_[dae_->parameter_offset_ + k] = value;
  bind_parameters();
}

void DaeContext::bind_parameters() {
  for (std::size_t k = 0; k < CompiledDae::kTapeKinds; ++k) dae_->tapes_[k]->bind(workspaces_[k].data(), packed_.data());
  ++parameter_epoch_;
}

const double* DaeContext::pack(const double* y, const double* yp, double cj) const {
  const std::size_t n = dae_->n_, ns = dae_->n_states_;
  std::memcpy(packed_.data(), y, n * sizeof(double));
  std::memcpy(packed_.data() + n, yp, ns * sizeof(double));
  packed_[n + ns] = cj;
  return packed_.data();
}

void DaeContext::evaluate(CompiledDae::TapeKind kind, double t, const double* y, const double* yp, double cj,
                          double* out) const {
  dae_->tapes_[kind]->evaluate(workspaces_[kind].data(), t, pack(y, yp, cj), out);
}

std::span<double> DaeContext::discrete_state() {
  return {packed_.data() + dae_->event_state_offset_, dae_->layout_.discrete_vars.size()};
}
std::span<double> DaeContext::pre_state() {
  return {packed_.data() + dae_->event_state_offset_ + dae_->layout_.discrete_vars.size(), dae_->layout_.pre_vars.size()};
}
std::span<double> DaeContext::relation_state() {
  return {packed_.data() + dae_->initial_slot_ + 1, dae_->relations_.size()};
}
std::span<const double> DaeContext::relation_state() const {
  return {packed_.data() + dae_->initial_slot_ + 1, dae_->relations_.size()};
}
void DaeContext::set_initial(bool initial) { packed_[dae_->initial_slot_] = initial ? 1.0 : 0.0; }

void DaeContext::residual(double t, const double* y, const double* yp, double* r) const {
  evaluate(CompiledDae::kResidual, t, y, yp, 0.0, r);
}

void DaeContext::jacobian(double t, const double* y, const double* yp, double cj, double* values) const {
  evaluate(CompiledDae::kJacobian, t, y, yp, cj, values);
}

void DaeContext::constraints(double t, const double* y, const double* yp, double* g) const {
  if (dae_->constraint_count_) evaluate(CompiledDae::kConstraint, t, y, yp, 0.0, g);
}

void DaeContext::constraint_jacobian(double t, const double* y, const double* yp, double* values) const {
  if (!dae_->constraint_entries_.empty()) evaluate(CompiledDae::kConstraintJacobian, t, y, yp, 0.0, values);
}

void DaeContext::residual_jacobian(double t, const double* y, const double* yp, double* values) const {
  if (!dae_->residual_entries_.empty()) evaluate(CompiledDae::kResidualJacobian, t, y, yp, 0.0, values);
}

void DaeContext::crossings(double t, const double* y, const double* yp, double* g) const {
  if (!dae_->relations_.empty()) evaluate(CompiledDae::kCrossing, t, y, yp, 0.0, g);
}

void DaeContext::crossing_slopes(double t, const double* y, const double* yp, double* slopes) const {
  if (!dae_->relations_.empty()) evaluate(CompiledDae::kSlope, t, y, yp, 0.0, slopes);
}

void DaeContext::discrete_update(double t, const double* y, const double* yp, double* values) const {
  if (!dae_->layout_.discrete_vars.empty()) evaluate(CompiledDae::kUpdate, t, y, yp, 0.0, values);
}

DaeContext::Outputs DaeContext::outputs(const std::vector<VarId>& vars) const {
  Outputs out;
  out.context_ = this;
  out.count_ = vars.size();
  std::vector<ExprId> exprs;
  exprs.reserve(vars.size());
  for (VarId v : vars) exprs.push_back(dae_->frozen_value_of_[v]);
  const FlatSystem& sys = dae_->sys_;
  out.tape_ = std::make_unique<Tape>(sys.pool, dae_->inputs_, exprs, sys.table_pointers(), sys.table2_pointers(),
                                     dae_->parameter_offset_);
  out.workspace_ = out.tape_->new_workspace();
  return out;
}

void DaeContext::Outputs::evaluate(double t, const double* y, const double* yp, double* out) const {
  const double* in = context_->pack(y, yp, 0.0);
  if (bound_epoch_ != context_->parameter_epoch_) {  // parameters set since the last evaluation
    tape_->bind(workspace_.data(), in);
    bound_epoch_ = context_->parameter_epoch_;
  }
  tape_->evaluate(workspace_.data(), t, in, out);
}

}  // namespace lever
