// Figures in plain words for the verdict, standard output and the report: a fitted parameter
// with its uncertainty only where it has one, a held-out change that reads as a change (a
// residual grown twentyfold is not "-2000 %"), and why the winner won over the runners-up.
#pragma once
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"

namespace lever::diagnose {

// "P = 248.3 +- 12 W"; "P = 248.3 W (uncertainty unresolved)" when it has none (NaN, or 0 for a
// fitted one); "c2 = 0 (not fitted)" for a parameter the data did not ask for. `plus_minus`: the
// sign between value and uncertainty ("+-" on a terminal, the Unicode one in HTML).
std::string parameter_words(const FittedParameter& p, const std::string& plus_minus = "+-");

// A held-out gain in % (a reduction of the residual): "falls by 12.3 %", "grows by 40.1 %",
// "grows 21.2-fold" beyond a doubling.
std::string residual_change_words(double gain_pct);

// The same as a table cell: "12.3", "-40.1", "x21.2" (beyond a doubling, the factor it grows by).
std::string gain_cell(double gain_pct);

// Why the first candidate (the winner) stands above the next two distinct effects: each one's
// failed gate, or for one that passed as well the evidence and held-out gain they compare by.
std::string why_it_won(const std::vector<CandidateResult>& ranked);

}  // namespace lever::diagnose
