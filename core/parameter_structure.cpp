#include "core/parameter_structure.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/number_text.hpp"

namespace lever {
namespace {

bool reads_only_parameters(const FlatSystem& sys, ExprId e) {
  if (sys.pool.depends_on_time(e)) return false;
  const std::vector<VarId> vars = sys.pool.variables(e);
  return std::all_of(vars.begin(), vars.end(), [&](VarId v) { return sys.is_parameter(v); });
}

std::vector<VarId> parameters_of(const FlatSystem& sys, ExprId e) {
  std::vector<VarId> out = sys.pool.variables(e);
  std::erase_if(out, [&](VarId v) { return !sys.is_parameter(v); });
  return out;
}

// What the structural analysis sees of an equation: the unknowns it reads, and for each whether it
// appears linearly with a coefficient it may divide by (which makes it explicitly solvable).
struct Shape {
  std::vector<VarId> unknowns;
  std::vector<bool> solvable;
  bool operator==(const Shape&) const = default;
};

Shape shape_of(FlatSystem& sys, ExprId e) {
  Shape s;
  for (VarId v : sys.pool.variables(e)) {
    if (sys.is_parameter(v)) continue;
    s.unknowns.push_back(v);
    const auto lin = sys.pool.linear_in(e, v);
    s.solvable.push_back(lin && known_nonzero(sys, lin->first));
  }
  return s;
}

ExprId with_values(FlatSystem& sys, ExprId e, const std::vector<VarId>& parameters) {
  return sys.pool.substitute(e, [&](VarId v) -> std::optional<ExprId> {
    if (std::find(parameters.begin(), parameters.end(), v) == parameters.end()) return std::nullopt;
    return sys.pool.constant(sys.variables[v].start);
  });
}

std::string quoted(const FlatEquation& eq) { return "\"" + eq.text + "\" (" + eq.component + ")"; }

void mark(FlatSystem& sys, VarId v, const std::string& reason) { sys.mark_structural(sys.pool.variable(v), reason); }

void classify(FlatSystem& sys, const FlatEquation& eq, ExprId residual) {
  const std::vector<VarId> params = parameters_of(sys, residual);
  if (params.empty()) return;
  // A relation between parameters alone picks a branch once and for all.
  sys.pool.map_relations(residual, [&](ExprId relation) -> std::optional<ExprId> {
    if (reads_only_parameters(sys, relation))
      for (VarId v : parameters_of(sys, relation)) mark(sys, v, "chooses a branch of " + quoted(eq));
    return std::nullopt;
  });
  const Shape symbolic = shape_of(sys, residual);
  if (shape_of(sys, with_values(sys, residual, params)) == symbolic) return;
  bool named = false;
  for (VarId v : params) {
    if (shape_of(sys, with_values(sys, residual, {v})) == symbolic) continue;
    mark(sys, v, "its value " + number_text(sys.variables[v].start) + " changes the structure of " + quoted(eq));
    named = true;
  }
  if (!named)  // only their values together do (R1 - R2 = 0)
    for (VarId v : params) mark(sys, v, "the values together change the structure of " + quoted(eq));
}

// The equations with what parameters pin substituted in. An equation with one continuous unknown
// and otherwise parameters (y = k, fn = fn_max*y) pins it, as alias elimination pins y = 0: the
// others then read the parameter where they read y, so that a branch on y or a product with y
// is seen to depend on k alone.
std::vector<ExprId> with_pins_substituted(FlatSystem& sys) {
  std::vector<ExprId> residuals;
  for (const FlatEquation& eq : sys.equations) residuals.push_back(eq.residual);
  std::vector<bool> pin(residuals.size(), false);
  std::unordered_map<VarId, ExprId> pinned;
  for (bool found = true; found;) {
    found = false;
    for (std::size_t k = 0; k < residuals.size(); ++k) {
      if (pin[k]) continue;
      std::vector<VarId> unknowns = sys.pool.variables(residuals[k]);
      std::erase_if(unknowns, [&](VarId v) { return sys.is_parameter(v); });
      if (unknowns.size() != 1 || unknowns.size() == sys.pool.variables(residuals[k]).size()) continue;
      const FlatVariable& var = sys.variables[unknowns[0]];
      if (var.input || var.discrete || var.derivative_of != kNoVar || pinned.count(unknowns[0])) continue;
      const auto lin = sys.pool.linear_in(residuals[k], unknowns[0]);
      if (!lin || !known_nonzero(sys, lin->first) || !reads_only_parameters(sys, lin->second)) continue;
      pinned[unknowns[0]] = sys.pool.div(sys.pool.neg(lin->second), lin->first);
      pin[k] = found = true;
    }
    if (!found) break;
    const auto replace = [&](VarId v) -> std::optional<ExprId> {
      if (auto it = pinned.find(v); it != pinned.end()) return it->second;
      return std::nullopt;
    };
    for (std::size_t k = 0; k < residuals.size(); ++k)
      if (!pin[k]) residuals[k] = sys.pool.substitute(residuals[k], replace);
  }
  return residuals;
}

}  // namespace

bool known_nonzero(const FlatSystem& sys, ExprId coefficient) {
  if (sys.pool.is_constant(coefficient)) return sys.pool.node(coefficient).value != 0.0;
  if (!reads_only_parameters(sys, coefficient)) return false;
  const double value = sys.parameter_value(coefficient);
  return value != 0.0 && std::isfinite(value);
}

void fold_structural_parameters(FlatSystem& sys) {
  const std::vector<ExprId> residuals = with_pins_substituted(sys);
  for (std::size_t k = 0; k < residuals.size(); ++k) classify(sys, sys.equations[k], residuals[k]);
  std::vector<VarId> structural;
  for (const FlatParameter& p : sys.parameters)
    if (!p.derived && !p.tunable) structural.push_back(p.var);
  std::sort(structural.begin(), structural.end());
  if (!structural.empty()) {
    const auto value = [&](VarId v) -> std::optional<ExprId> {
      if (!std::binary_search(structural.begin(), structural.end(), v)) return std::nullopt;
      return sys.pool.constant(sys.variables[v].start);
    };
    for (FlatEquation& eq : sys.equations) eq.residual = sys.pool.substitute(eq.residual, value);
  }
  for (FlatParameter& p : sys.parameters) {
    if (!p.derived) continue;
    for (VarId v : parameters_of(sys, p.value_expr)) {
      const FlatParameter& source = sys.parameters[sys.variables[v].parameter];
      if (source.tunable) continue;
      p.tunable = false;
      p.structural_reason = "follows " + source.name + ", which is structural";
      break;
    }
  }
}

}  // namespace lever
