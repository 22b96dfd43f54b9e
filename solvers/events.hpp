// Event handling: relations held between events, discrete variables updated at them.
//
// At an event (a relation's crossing function hit zero, or the start), relations take their new
// values, the discrete equations are evaluated with pre() set to the values before, the
// continuous algebraic unknowns are re-solved, and this repeats until nothing changes (event
// iteration). A relation that keeps flipping at one instant is chattering: reported by name.
#pragma once
#include <set>
#include <string>
#include <vector>

#include "core/compile.hpp"
#include "core/flat_system.hpp"
#include "core/structure.hpp"
#include "solvers/initializer.hpp"

namespace lever {

class EventHandler {
 public:
  // horizon: the simulated time span; more than 100 events in a row, each within 1e-9 of it
  // from the one before, are reported as chattering.
  EventHandler(DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout, double horizon);

  bool any() const { return dae_.relation_count() > 0 || !layout_.discrete_vars.empty(); }
  // Discrete variables and pre() at their start values, relations evaluated at the start values.
  void prepare_start(double t0);
  // Event iteration at t. crossed[k] (may be null) is +1/-1 if relation k's crossing function
  // rose/fell through zero at t; its new value follows that direction. y, yp (both size
  // dae.size()) are updated to a consistent point. Returns the number of iterations.
  int iterate(double t, std::vector<double>& y, std::vector<double>& yp, const int* crossed);
  long events() const { return events_; }
  // IDA's root functions: each relation's crossing function with hysteresis around its held
  // value, so that a relation sitting exactly at zero after an event (a ramp starting from 0)
  // still fires once it moves away, and a relation cannot flip on round-off.
  void root_functions(double t, const double* y, const double* yp, double* r) const;
  // The next instant after t at which a time-event relation (CompiledDae::is_time_event) flips,
  // or +infinity; due[k] (size relation_count()) gets that relation's crossing direction there
  // (+1/-1, 0 for the others), ready to pass to iterate() as `crossed`.
  double next_time_event(double t, const std::vector<double>& y, const std::vector<double>& yp,
                         std::vector<int>& due) const;
  // Ends the initial event iteration: initial() is false from now on.
  void started() { dae_.set_initial(false); }

 private:
  // Whether relation k holds, given its crossing value g and its held value (hysteresis).
  bool holds(std::size_t k, double g, bool held) const;
  // Relation k's root function: its crossing value moved by the hysteresis band off its held side.
  double root_value(std::size_t k, double g, bool held) const;
  void update_pre(double t, const std::vector<double>& y, const std::vector<double>& yp);
  void settle(double t, std::vector<double>& y, std::vector<double>& yp, const int* crossed,
              std::set<std::size_t>& flipping);
  std::string relation_names(const std::set<std::size_t>& relations) const;
  void mask_irrelevant_relations(double t, const std::vector<double>& y, const std::vector<double>& yp);

  DaeContext& dae_;
  const FlatSystem& sys_;
  const DaeLayout& layout_;
  double horizon_;
  EventReinitializer reinitialize_;
  DaeContext::Outputs pre_sources_;  // the variables pre() refers to
  std::vector<char> active_;  // per relation: its root function is watched until the next event
  long events_ = 0;
  double last_event_time_ = -1e300;
  int burst_ = 0;
};

}  // namespace lever
