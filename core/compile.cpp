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
  packed_.assign(inputs_.size(), 0.0);
  for (std::size_t k = 0; k < parameter_index_.size(); ++k) packed_[parameter_offset_ + k] = parameter(k).value;
  const auto tables = sys_.table_pointers();
  const auto tables2 = sys_.table2_pointers();

  residual_tape_ = std::make_unique<Tape>(pool, inputs_, residuals, tables, tables2, parameter_offset_);
  crossing_tape_ = std::make_unique<Tape>(pool, inputs_, crossings, tables, tables2, parameter_offset_);
  update_tape_ = std::make_unique<Tape>(pool, inputs_, updates, tables, tables2, parameter_offset_);
  slope_tape_ = std::make_unique<Tape>(pool, inputs_, slopes, tables, tables2, parameter_offset_);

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
  jacobian_tape_ = std::make_unique<Tape>(pool, inputs_, jac_exprs, tables, tables2, parameter_offset_);
  residual_jac_tape_ = std::make_unique<Tape>(pool, inputs_, partial_exprs, tables, tables2, parameter_offset_);

  constraint_count_ = constraints.size();
  constraint_tape_ = std::make_unique<Tape>(pool, inputs_, constraints, tables, tables2, parameter_offset_);
  std::vector<ExprId> constraint_partials;
  constraint_entries_ = partials(constraints, constraint_partials);
  constraint_jac_tape_ = std::make_unique<Tape>(pool, inputs_, constraint_partials, tables, tables2, parameter_offset_);
  bind_parameters();
}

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

const double* CompiledDae::pack(const double* y, const double* yp, double cj) const {
  std::memcpy(packed_.data(), y, n_ * sizeof(double));
  std::memcpy(packed_.data() + n_, yp, n_states_ * sizeof(double));
  packed_[n_ + n_states_] = cj;
  return packed_.data();
}

std::span<double> CompiledDae::discrete_state() {
  return {packed_.data() + event_state_offset_, layout_.discrete_vars.size()};
}
std::span<double> CompiledDae::pre_state() {
  return {packed_.data() + event_state_offset_ + layout_.discrete_vars.size(), layout_.pre_vars.size()};
}
std::span<double> CompiledDae::relation_state() { return {packed_.data() + initial_slot_ + 1, relations_.size()}; }
std::span<const double> CompiledDae::relation_state() const {
  return {packed_.data() + initial_slot_ + 1, relations_.size()};
}
void CompiledDae::set_initial(bool initial) { packed_[initial_slot_] = initial ? 1.0 : 0.0; }

std::size_t CompiledDae::find_parameter(const std::string& name) const {
  for (std::size_t k = 0; k < parameter_index_.size(); ++k)
    if (parameter(k).name == name) return k;
  return static_cast<std::size_t>(-1);
}

void CompiledDae::set_parameter(std::size_t k, double value) {
  const FlatParameter& p = parameter(k);
  if (!p.tunable)
    throw InputError("parameter '" + p.name + "' is structural (" + p.structural_reason + "): changing it needs a rebuild");
  packed_[parameter_offset_ + k] = value;
  bind_parameters();
}

void CompiledDae::bind_parameters() {
  for (Tape* tape : {residual_tape_.get(), jacobian_tape_.get(), constraint_tape_.get(), constraint_jac_tape_.get(),
                     residual_jac_tape_.get(), crossing_tape_.get(), update_tape_.get(), slope_tape_.get()})
    tape->bind(packed_.data());
  ++parameter_epoch_;
}

void CompiledDae::crossings(double t, const double* y, const double* yp, double* g) const {
  if (!relations_.empty()) crossing_tape_->evaluate(t, pack(y, yp, 0.0), g);
}

void CompiledDae::crossing_slopes(double t, const double* y, const double* yp, double* slopes) const {
  if (!relations_.empty()) slope_tape_->evaluate(t, pack(y, yp, 0.0), slopes);
}

void CompiledDae::discrete_update(double t, const double* y, const double* yp, double* values) const {
  if (!layout_.discrete_vars.empty()) update_tape_->evaluate(t, pack(y, yp, 0.0), values);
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

void CompiledDae::residual(double t, const double* y, const double* yp, double* r) const {
  residual_tape_->evaluate(t, pack(y, yp, 0.0), r);
}

void CompiledDae::jacobian(double t, const double* y, const double* yp, double cj, double* values) const {
  jacobian_tape_->evaluate(t, pack(y, yp, cj), values);
}

void CompiledDae::constraints(double t, const double* y, const double* yp, double* g) const {
  if (constraint_count_) constraint_tape_->evaluate(t, pack(y, yp, 0.0), g);
}

void CompiledDae::constraint_jacobian(double t, const double* y, const double* yp, double* values) const {
  if (!constraint_entries_.empty()) constraint_jac_tape_->evaluate(t, pack(y, yp, 0.0), values);
}

void CompiledDae::residual_jacobian(double t, const double* y, const double* yp, double* values) const {
  if (!residual_entries_.empty()) residual_jac_tape_->evaluate(t, pack(y, yp, 0.0), values);
}

CompiledDae::Outputs CompiledDae::outputs(const std::vector<VarId>& vars) const {
  Outputs out;
  out.dae_ = this;
  out.count_ = vars.size();
  std::vector<ExprId> exprs;
  exprs.reserve(vars.size());
  for (VarId v : vars) exprs.push_back(frozen_value_of_[v]);
  out.tape_ = std::make_unique<Tape>(sys_.pool, inputs_, exprs, sys_.table_pointers(), sys_.table2_pointers(),
                                     parameter_offset_);
  out.tape_->bind(packed_.data());
  out.bound_epoch_ = parameter_epoch_;
  return out;
}

void CompiledDae::Outputs::evaluate(double t, const double* y, const double* yp, double* out) const {
  const double* in = dae_->pack(y, yp, 0.0);
  if (bound_epoch_ != dae_->parameter_epoch_) {
    tape_->bind(in);
    bound_epoch_ = dae_->parameter_epoch_;
  }
  tape_->evaluate(t, in, out);
}

}  // namespace lever
