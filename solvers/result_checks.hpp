// What a run's results must satisfy at every output time, checked as they are sampled:
//   - every value finite: the first that turns NaN or infinite (log of a negative number, a
//     division by zero) stops the run, naming the time, the variable and its equation;
//   - every variable within its declared min and max;
//   - every assert(condition, "message") of the components: an error stops the run, a warning is
//     printed once (on standard error) and the run goes on.
// A stop is a SolverError (exit 1), instead of a result file full of "nan" or an SOC of -3.8.
#pragma once
#include <string>
#include <vector>

#include "core/compile.hpp"
#include "core/flat_system.hpp"
#include "core/structure.hpp"

namespace lever {

class ResultChecks {
 public:
  ResultChecks(const CompiledDae& dae, const FlatSystem& sys, const DaeLayout& layout, const std::vector<VarId>& outputs);

  // `row` holds the outputs' values in the order given to the constructor.
  void check(double t, const double* y, const double* yp, const std::vector<double>& row);

 private:
  [[noreturn]] void non_finite(double t, VarId v, double value) const;
  std::string equation_of(VarId v) const;

  const FlatSystem& sys_;
  const DaeLayout& layout_;
  std::vector<VarId> outputs_;
  // The variables bounds and asserts read, sampled on their own (they need not be outputs).
  std::vector<VarId> watched_;
  std::vector<VarId> bounded_;  // watched variables with a min or a max
  CompiledDae::Outputs sampler_;
  std::vector<double> values_;
  std::vector<bool> warned_;  // per assert: a warning already printed
};

}  // namespace lever
