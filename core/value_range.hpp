// min and max on a declaration (Modelica's names): reading them, evaluating them in an instance's
// scope, and the tolerance a run is allowed past them.
#pragma once
#include <cmath>
#include <string>

#include <toml++/toml.h>

#include "core/declarations.hpp"

namespace lever {

// The `min` and `max` keys of a parameter's or variable's table.
ValueRange read_value_range(const toml::table& t, const std::string& file, const std::string& name);

// Evaluated bounds; -inf/+inf where none is declared.
struct Bounds {
  double min = -INFINITY, max = INFINITY;
  SourceLoc min_where, max_where;
  bool any() const { return std::isfinite(min) || std::isfinite(max); }
};

// How far past a bound a computed value may lie before it counts as leaving it: the integrator's
// results are accurate to its tolerance, not exactly (SOC = 1 - 1e-12 at a full charge).
inline double bound_slack(double bound) { return 1e-6 * std::max(1.0, std::abs(bound)); }

// "" when `value` is within `b` (with slack when `slack`), else "is below its min 0" and the like.
std::string bounds_violation(double value, const Bounds& b, bool slack);

}  // namespace lever
