#include "solvers/result_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace lever {
namespace {

std::string at_time(double t) {
  char text[64];
  std::snprintf(text, sizeof text, "at t = %.9g s", t);
  return text;
}

std::string located(const SourceLoc& where) {
  return where.file.empty() ? std::string() : " (" + where.file + ":" + std::to_string(where.line) + ")";
}

}  // namespace

ResultChecks::ResultChecks(const CompiledDae& dae, const FlatSystem& sys, const DaeLayout& layout,
                           const std::vector<VarId>& outputs)
    : sys_(sys), layout_(layout), outputs_(outputs), warned_(sys.asserts.size(), false) {
  for (VarId v = 0; v < sys.variables.size(); ++v)
    if (sys.variables[v].bounds.any() && v < layout.observable.size() && layout.observable[v]) bounded_.push_back(v);
  watched_ = bounded_;
  for (const FlatAssert& a : sys.asserts)
    for (VarId v : sys.pool.variables(a.condition))
      if (std::find(watched_.begin(), watched_.end(), v) == watched_.end()) watched_.push_back(v);
  sampler_ = dae.outputs(watched_);
  values_.resize(watched_.size());
}

void ResultChecks::check(double t, const double* y, const double* yp, const std::vector<double>& row) {
  const std::size_t n = layout_.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(y[i])) non_finite(t, layout_.y_vars[i], y[i]);
  for (std::size_t i = 0; i < layout_.n_states; ++i)
    if (!std::isfinite(yp[i])) non_finite(t, layout_.yp_vars[i], yp[i]);
  for (std::size_t k = 0; k < row.size(); ++k)
    if (!std::isfinite(row[k])) non_finite(t, outputs_[k], row[k]);
  if (watched_.empty()) return;
  sampler_.evaluate(t, y, yp, values_.data());
  for (std::size_t k = 0; k < bounded_.size(); ++k) {  // bounded_ is watched_'s head
    const FlatVariable& var = sys_.variables[bounded_[k]];
    if (!std::isfinite(values_[k])) non_finite(t, bounded_[k], values_[k]);
    const std::string why = bounds_violation(values_[k], var.bounds, true);
    if (why.empty()) continue;
    const SourceLoc& declared = values_[k] < var.bounds.min ? var.bounds.min_where : var.bounds.max_where;
    throw SolverError(at_time(t) + " " + var.name + " = " + number_text(values_[k]) + " " + why +
                      located(declared) + equation_of(bounded_[k]));
  }
  for (std::size_t a = 0; a < sys_.asserts.size(); ++a) {
    const FlatAssert& check = sys_.asserts[a];
    const auto value_of = [&](VarId v) {
      return values_[static_cast<std::size_t>(std::find(watched_.begin(), watched_.end(), v) - watched_.begin())];
    };
    if (sys_.pool.evaluate(check.condition, value_of, t) != 0.0) continue;
    const std::string message = at_time(t) + " " + check.component + ": " + check.message + "\n  assert " +
                                check.text + located(check.where);
    if (!check.warning) throw SolverError(message);
    if (!warned_[a]) std::cerr << "lever: warning: " << message << "\n";
    warned_[a] = true;
  }
}

std::string ResultChecks::equation_of(VarId v) const {
  // The equation the matching assigned it to (for a state, the one that gives its derivative).
  const VarId derivative = sys_.variables[v].derivative;
  for (const EquationInfo& e : layout_.equations) {
    if (e.solves != v && (derivative == kNoVar || e.solves != derivative)) continue;
    return "\n  computed by " + e.component + ": " + e.text + located(e.where);
  }
  return {};
}

void ResultChecks::non_finite(double t, VarId v, double value) const {
  throw SolverError(at_time(t) + " " + sys_.variables[v].name + " became " +
                    (std::isnan(value) ? "NaN" : (value > 0 ? "+infinity" : "-infinity")) + equation_of(v));
}

}  // namespace lever
