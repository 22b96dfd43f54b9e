// Time integration with SUNDIALS IDA: KLU sparse direct solves with the analytic Jacobian
// (dense LU for systems small enough that it is faster), output on a fixed interval.
#pragma once
#include <string>
#include <vector>

#include "core/compile.hpp"
#include "core/flat_system.hpp"
#include "core/structure.hpp"
#include "solvers/results.hpp"

namespace lever {

enum class LinearSolver { Automatic, Dense, Klu };

struct SimulationOptions {
  double start_time = 0.0;
  double stop_time = 1.0;
  double interval = 0.0;  // 0: (stop - start) / 500
  double rtol = 1e-6;
  double atol = 0.0;      // 0: rtol * max(1, |start value|) per variable
  LinearSolver linear_solver = LinearSolver::Automatic;  // Automatic: dense up to kDenseLimit unknowns
};

// The options a netlist's [settings] ask for.
inline SimulationOptions options_from(const Settings& s) {
  SimulationOptions o;
  o.start_time = s.start_time;
  o.stop_time = s.stop_time;
  o.interval = s.interval;
  o.rtol = s.rtol;
  o.atol = s.atol;
  return o;
}

struct SolverStats {
  long steps = 0;
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  long factorizations = 0;  // linear solver setups: one numeric LU each
  long symbolic_analyses = 0;  // KLU orderings of the sparsity pattern (0 with dense LU)
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  int initialization_iterations = 0;
  long events = 0;  // event iterations run (the start counts as one when the model has events)
  std::size_t size = 0;
  std::size_t jacobian_nonzeros = 0;
  std::string linear_solver;
};

// Systems at most this large use dense LU. Measured (bench LinearSolverChoice, RC ladders):
// equal within noise up to 8 unknowns, KLU faster from 16 (0.57 vs 0.61 ms a run) and 32
// (0.93 vs 1.23 ms); DESIGN.md's crossover of about 20 was for a denser Jacobian.
inline constexpr std::size_t kDenseLimit = 8;

// Integrates one run from consistent initial values and samples `outputs` (flat variables) at
// every output time. The run's parameters and start values are the context's; it also holds the
// event state, so concurrent runs of one compiled model each need their own context. Throws
// SolverError naming the time, step size and the variables with the largest error
// contributions when IDA fails.
Results simulate(DaeContext& run, const SimulationOptions& options, const std::vector<VarId>& outputs,
                 SolverStats* stats = nullptr);
// The same in a fresh context: the parameters and start values the model was built with.
Results simulate(const CompiledDae& dae, const FlatSystem& sys, const DaeLayout& layout,
                 const SimulationOptions& options, const std::vector<VarId>& outputs, SolverStats* stats = nullptr);

}  // namespace lever
