// A run whose results stop being numbers is stopped: the first value that turns NaN or infinite
// (log of a negative number, a division by zero) ends it with a SolverError naming the time, the
// variable and the equation that computes it, instead of a result file full of "nan".
#pragma once
#include <string>
#include <vector>

#include "core/flat_system.hpp"
#include "core/structure.hpp"

namespace lever {

class FiniteResults {
 public:
  FiniteResults(const FlatSystem& sys, const DaeLayout& layout, const std::vector<VarId>& outputs);

  // Throws SolverError when an unknown of the solver (y, then y'), or else a sampled output, is not
  // finite at time t; `row` holds the outputs' values in the order given to the constructor.
  void check(double t, const double* y, const double* yp, const std::vector<double>& row) const;

 private:
  [[noreturn]] void fail(double t, VarId v, double value) const;

  const FlatSystem& sys_;
  const DaeLayout& layout_;
  std::vector<VarId> outputs_;
};

}  // namespace lever
