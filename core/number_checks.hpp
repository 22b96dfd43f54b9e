// The ranges a number read from the user must lie in, checked where it enters (netlist settings,
// parameters, command-line options, maps), so that a NaN or an infinity never reaches the solver.
#pragma once
#include <cmath>
#include <string>

#include "core/number_text.hpp"

namespace lever {

enum class NumberRange {
  Finite,       // any finite number
  NonNegative,  // finite and >= 0
  Positive,     // finite and > 0
};

// Why `value` is outside `range` ("is not a finite number", "must be > 0"), or "" when it is inside.
inline std::string range_violation(double value, NumberRange range) {
  if (!std::isfinite(value)) return "is not a finite number";
  if (range == NumberRange::NonNegative && value < 0) return "must be >= 0";
  if (range == NumberRange::Positive && !(value > 0)) return "must be > 0";
  return {};
}

// "rtol = -1 must be > 0": the name and the value as the user wrote them, then the rule.
inline std::string range_message(const std::string& name, double value, NumberRange range) {
  return name + " = " + number_text(value) + " " + range_violation(value, range);
}

}  // namespace lever
