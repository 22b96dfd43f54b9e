// Line figures from chosen signals: one panel per unit by default, or as the user groups them
// (--panels "a,b;c"), over time or against another signal (--x).
#pragma once
#include <string>
#include <vector>

#include "apps/lever/plot_figure.hpp"
#include "apps/lever/plot_signals.hpp"

namespace lever::cli {

// A series others are compared with, by its name: a target, reference or setpoint
// ("cycle.v_target"), drawn as a reference (Curve::reference).
bool is_reference_name(const std::string& name);

// One figure per unit, in the order the units first appear among `chosen`; a signal whose unit
// is unknown gets a panel of its own (its axis says so).
std::vector<LineFigure> panels_by_unit(const SignalTable& table, const std::vector<std::size_t>& chosen);

// One figure per ';'-separated group of patterns (select_signals). A panel shows at most two
// units: the first on the left axis, the second on the right; a third is an InputError.
std::vector<LineFigure> panels_as_given(const SignalTable& table, const std::string& panels);

// The figure against the column `x` instead of time: points sorted by x (rows where x is missing
// left out), grouped with every other figure against the same x.
LineFigure against(const LineFigure& figure, const SignalColumn& x);

}  // namespace lever::cli
