// Consistent initial values: y(t0), y'(t0) with F = 0, the index-reduction constraints and
// fixed start values holding.
//
// IDACalcIC cannot do this alone: it keeps every differential variable at its start value, but a
// constraint removed by index reduction (w1 = 10*w2 between two inertias) must still hold at t0,
// so some states have to move. Which ones is a structural choice made here by matching: states
// whose start was not written move first, then states with a written but not fixed start; a fixed
// start never moves. Then one damped Newton iteration on the whole square system.
#pragma once
#include <memory>
#include <vector>

#include "core/compile.hpp"
#include "core/flat_system.hpp"
#include "core/structure.hpp"

namespace lever {

struct InitialValues {
  std::vector<double> y, yp;
  std::vector<VarId> released;  // states whose start values were adjusted
  int newton_iterations = 0;
};

// Throws InputError when the fixed start values over-determine the constraints (naming them),
// SolverError when Newton does not converge (naming the worst equations).
InitialValues initialize(const DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout, double t0);

// After an event: keeps the states of y, solves the algebraic part of y and the derivatives y'
// (y' has size dae.size(); only its first dae.states() entries are used) from the current guess.
// Which unknowns each equation determines, and the LU ordering of that system, are structural:
// found at the first event and kept for the run (a drive cycle has hundreds of events).
class EventReinitializer {
 public:
  EventReinitializer(const DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout);
  ~EventReinitializer();
  void operator()(double t, std::vector<double>& y, std::vector<double>& yp);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t states_;
};

}  // namespace lever
