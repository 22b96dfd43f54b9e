#include "core/compile.hpp"

#include <algorithm>
#include <cstring>
#include <map>

namespace lever {

CompiledDae::CompiledDae(FlatSystem& sys, const DaeLayout& layout)
    : sys_(sys), layout_(layout), n_(layout.size()), n_states_(layout.n_states) {
  FlatVariable cj;
  cj.name = "$cj";
  cj_ = sys_.add_variable(std::move(cj));
  inputs_ = layout.y_vars;
  inputs_.insert(inputs_.end(), layout.yp_vars.begin(), layout.yp_vars.end());
  inputs_.push_back(cj_);
  packed_.resize(inputs_.size());
  const auto tables = sys_.table_pointers();
  ExprPool& pool = sys_.pool;

  residual_tape_ = std::make_unique<Tape>(pool, inputs_, layout.residuals, tables);

  // Jacobian entries dF_i/dy_j + cj*dF_i/dy'_j, sorted into compressed columns.
  std::vector<ExprId> partial_exprs;
  residual_entries_ = partials(layout.residuals, partial_exprs);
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
  jacobian_tape_ = std::make_unique<Tape>(pool, inputs_, jac_exprs, tables);
  residual_jac_tape_ = std::make_unique<Tape>(pool, inputs_, partial_exprs, tables);

  constraint_count_ = layout.constraints.size();
  constraint_tape_ = std::make_unique<Tape>(pool, inputs_, layout.constraints, tables);
  std::vector<ExprId> constraint_partials;
  constraint_entries_ = partials(layout.constraints, constraint_partials);
  constraint_jac_tape_ = std::make_unique<Tape>(pool, inputs_, constraint_partials, tables);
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
  for (VarId v : vars) exprs.push_back(layout_.value_of[v]);
  out.tape_ = std::make_unique<Tape>(sys_.pool, inputs_, exprs, sys_.table_pointers());
  return out;
}

void CompiledDae::Outputs::evaluate(double t, const double* y, const double* yp, double* out) const {
  tape_->evaluate(t, dae_->pack(y, yp, 0.0), out);
}

}  // namespace lever
