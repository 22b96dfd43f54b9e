#include "solvers/finite_results.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace lever {

FiniteResults::FiniteResults(const FlatSystem& sys, const DaeLayout& layout, const std::vector<VarId>& outputs)
    : sys_(sys), layout_(layout), outputs_(outputs) {}

void FiniteResults::check(double t, const double* y, const double* yp, const std::vector<double>& row) const {
  const std::size_t n = layout_.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(y[i])) fail(t, layout_.y_vars[i], y[i]);
  for (std::size_t i = 0; i < layout_.n_states; ++i)
    if (!std::isfinite(yp[i])) fail(t, layout_.yp_vars[i], yp[i]);
  for (std::size_t k = 0; k < row.size(); ++k)
    if (!std::isfinite(row[k])) fail(t, outputs_[k], row[k]);
}

void FiniteResults::fail(double t, VarId v, double value) const {
  char head[200];
  std::snprintf(head, sizeof head, "at t = %.9g s %s became %s", t, sys_.variables[v].name.c_str(),
                std::isnan(value) ? "NaN" : (value > 0 ? "+infinity" : "-infinity"));
  std::string message = head;
  // The equation the matching assigned to it (for a state, the one that gives its derivative).
  const VarId derivative = sys_.variables[v].derivative;
  for (const EquationInfo& e : layout_.equations) {
    if (e.solves != v && (derivative == kNoVar || e.solves != derivative)) continue;
    message += "\n  computed by " + e.component + ": " + e.text;
    if (!e.where.file.empty()) message += " (" + e.where.file + ":" + std::to_string(e.where.line) + ")";
    break;
  }
  throw SolverError(message);
}

}  // namespace lever
