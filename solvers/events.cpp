#include "solvers/events.hpp"

#include <cstdio>
#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <utility>

#include "solvers/initializer.hpp"

namespace lever {
namespace {

constexpr int kMaxIterations = 50;
constexpr int kMaxBurst = 100;          // events in a row, each close to the one before
constexpr double kBurstWindow = 1e-9;   // "close": this fraction of the simulated horizon
constexpr double kHysteresis = 1e-10;  // in the units of each crossing function a - b

// Times in messages: enough digits to tell events 1e-10 s apart.
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g s", t);
  return text;
}

std::vector<VarId> pre_bases(const FlatSystem& sys, const DaeLayout& layout) {
  std::vector<VarId> out;
  for (VarId p : layout.pre_vars) out.push_back(sys.variables[p].pre_of);
  return out;
}

}  // namespace

EventHandler::EventHandler(DaeContext& dae, const FlatSystem& sys, const DaeLayout& layout, double horizon)
    : dae_(dae),
      sys_(sys),
      layout_(layout),
      horizon_(horizon),
      reinitialize_(dae, sys, layout),
      pre_sources_(dae.outputs(pre_bases(sys, layout))) {}

void EventHandler::prepare_start(double t0) {
  dae_.set_initial(true);
  auto discrete = dae_.discrete_state();
  for (std::size_t d = 0; d < discrete.size(); ++d) discrete[d] = dae_.start(layout_.discrete_vars[d]);
  auto pre = dae_.pre_state();
  for (std::size_t p = 0; p < pre.size(); ++p) pre[p] = dae_.start(sys_.variables[layout_.pre_vars[p]].pre_of);
  std::vector<double> y(dae_.size()), yp(dae_.size(), 0.0), g(dae_.relation_count());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = dae_.start(layout_.y_vars[i]);
  // Relations may depend on other relations (a Step's output inside fn <= 0): settle them.
  auto relations = dae_.relation_state();
  for (int round = 0; round < kMaxIterations; ++round) {
    dae_.crossings(t0, y.data(), yp.data(), g.data());
    bool changed = false;
    for (std::size_t k = 0; k < g.size(); ++k) {
      const double value = dae_.relation_holds(k, g[k]) ? 1.0 : 0.0;
      changed = changed || value != relations[k];
      relations[k] = value;
    }
    if (!changed) break;
  }
}

// Orderings hold when s*g > 0 (s = +1 for > and >=, -1 for < and <=). A held relation changes
// only once s*g passes the far side of a band of +-kHysteresis.
static double ordering_sign(Op op) { return op == Op::Gt || op == Op::Ge ? 1.0 : -1.0; }

bool EventHandler::holds(std::size_t k, double g, bool held) const {
  const Op op = dae_.relation_op(k);
  if (op == Op::Eq || op == Op::Ne) return dae_.relation_holds(k, g);
  const double s = ordering_sign(op) * g;
  return held ? s > -kHysteresis : s > kHysteresis;
}

void EventHandler::root_functions(double t, const double* y, const double* yp, double* r) const {
  dae_.crossings(t, y, yp, r);
  const std::span<const double> relations = std::as_const(dae_).relation_state();
  for (std::size_t k = 0; k < dae_.relation_count(); ++k) {
    const Op op = dae_.relation_op(k);
    const bool watched = !dae_.is_time_event(k) && (active_.empty() || active_[k]);
    if (!watched) r[k] = 1.0;  // scheduled by next_time_event, or masked until the next event
    if (op == Op::Eq || op == Op::Ne || !watched) continue;
    r[k] = root_value(k, r[k], relations[k] != 0.0);
  }
}

double EventHandler::root_value(std::size_t k, double g, bool held) const {
  return ordering_sign(dae_.relation_op(k)) * g + (held ? kHysteresis : -kHysteresis);
}

double EventHandler::next_time_event(double t, const std::vector<double>& y, const std::vector<double>& yp,
                                     std::vector<int>& due) const {
  const std::size_t nr = dae_.relation_count();
  std::vector<double> g(nr), slope(nr), at(nr, INFINITY);
  dae_.crossings(t, y.data(), yp.data(), g.data());
  dae_.crossing_slopes(t, y.data(), yp.data(), slope.data());
  const std::span<const double> relations = std::as_const(dae_).relation_state();
  double next = INFINITY;
  for (std::size_t k = 0; k < nr; ++k) {
    if (!dae_.is_time_event(k)) continue;
    const double rate = ordering_sign(dae_.relation_op(k)) * slope[k];
    if (rate == 0.0) continue;
    const double when = t - root_value(k, g[k], relations[k] != 0.0) / rate;
    if (when > t) next = std::min(next, at[k] = when);
  }
  const double same = 1e-14 * std::max(1.0, std::abs(next));
  for (std::size_t k = 0; k < nr; ++k)
    due[k] = std::abs(at[k] - next) <= same ? (slope[k] * ordering_sign(dae_.relation_op(k)) > 0 ? 1 : -1) : 0;
  return next;
}

void EventHandler::update_pre(double t, const std::vector<double>& y, const std::vector<double>& yp) {
  auto pre = dae_.pre_state();
  if (!pre.empty()) pre_sources_.evaluate(t, y.data(), yp.data(), pre.data());
}

int EventHandler::iterate(double t, std::vector<double>& y, std::vector<double>& yp, const int* crossed) {
  ++events_;
  // Events piling up (each settling, but the next root right away or within a sliver of the
  // horizon: a switch that pushes its own crossing function back across zero) chatter too.
  const double close = std::max(1e-12 * std::max(1.0, std::abs(t)), kBurstWindow * horizon_);
  burst_ = std::abs(t - last_event_time_) <= close ? burst_ + 1 : 0;
  last_event_time_ = t;
  if (burst_ > kMaxBurst && crossed) {
    std::set<std::size_t> triggers;
    for (std::size_t k = 0; k < dae_.relation_count(); ++k)
      if (crossed[k]) triggers.insert(k);
    throw SolverError("chattering at t = " + seconds(t) + ": " + std::to_string(burst_) + " events each within " +
                      seconds(close) + " of the one before, the last triggered by:" + relation_names(triggers));
  }
  std::set<std::size_t> flipping;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    update_pre(t, y, yp);
    const auto discrete = dae_.discrete_state();
    const std::vector<double> before(discrete.begin(), discrete.end());
    settle(t, y, yp, iteration == 1 ? crossed : nullptr, flipping);
    if (std::equal(before.begin(), before.end(), discrete.begin())) {
      mask_irrelevant_relations(t, y, yp);
      return iteration;
    }
  }
  throw SolverError("chattering at t = " + seconds(t) + ": after " + std::to_string(kMaxIterations) +
                    " event iterations these conditions still change:" + relation_names(flipping));
}

// One pass of event iteration, pre() fixed: relations, discrete variables and the continuous
// unknowns made consistent with each other. Discrete variables in a mixed loop keep their value
// (the guess) until the others have settled for it; only then do they move, as in Modelica where
// a mixed system starts from the pre() values. (A clutch that has just stopped slipping would
// otherwise test its breakaway torque against the sliding solution and never lock.)
void EventHandler::settle(double t, std::vector<double>& y, std::vector<double>& yp, const int* crossed,
                          std::set<std::size_t>& flipping) {
  const std::size_t nr = dae_.relation_count();
  std::vector<double> g(nr), updated(layout_.discrete_vars.size());
  bool stale = true;  // y, yp not yet solved for the current relations and discrete values
  for (int pass = 1; pass <= kMaxIterations; ++pass) {
    flipping.clear();
    dae_.crossings(t, y.data(), yp.data(), g.data());
    auto relations = dae_.relation_state();
    for (std::size_t k = 0; k < nr; ++k) {
      // A relation whose root function fired changes value (once); the others follow their
      // crossing value through the hysteresis band.
      const bool fired = crossed && crossed[k] && pass == 1;
      const double value = fired ? 1.0 - relations[k] : (holds(k, g[k], relations[k] != 0.0) ? 1.0 : 0.0);
      if (value != relations[k]) {
        relations[k] = value;
        flipping.insert(k);
      }
    }
    dae_.discrete_update(t, y.data(), yp.data(), updated.data());
    auto discrete = dae_.discrete_state();
    bool moved = false;
    for (bool mixed : {false, true}) {
      for (std::size_t d = 0; d < updated.size(); ++d)
        if (layout_.discrete_mixed[d] == mixed && updated[d] != discrete[d]) {
          discrete[d] = updated[d];
          moved = true;
        }
      if (moved) break;
    }
    if (!moved && flipping.empty() && !stale) return;
    reinitialize_(t, y, yp);
    stale = false;
  }
  throw SolverError("chattering at t = " + seconds(t) + ": the relations and discrete variables found no " +
                    "consistent state in " + std::to_string(kMaxIterations) + " passes; still changing:" +
                    relation_names(flipping));
}

// A relation read only by discrete updates matters between events only if its crossing could
// change some update's value in the present mode: a free clutch's "sa > tau0_max" is read only
// under pre(mode) == 0 and would otherwise stop the integrator each time the slip acceleration
// changes sign (393 of 472 events on a Volt UDDS run), and the lower edge of a hysteresis band
// cannot change a switch that is already on. Masked relations may change unseen, so the test is
// three-valued: relations are made unknown one at a time, greedily, and one stays unknown only if
// every update keeps its value with it and all those before it unknown. (Making them all unknown
// at once, as this first did, watched every relation of an update that reads several: 1,706
// events on the Volt's US06 with the engine, most of them idle.)
void EventHandler::mask_irrelevant_relations(double t, const std::vector<double>& y, const std::vector<double>& yp) {
  const std::size_t nr = dae_.relation_count();
  active_.assign(nr, 1);
  if (layout_.discrete_vars.empty()) return;
  auto relations = dae_.relation_state();
  const std::vector<double> held(relations.begin(), relations.end());
  std::vector<double> now(layout_.discrete_vars.size()), trial(now.size());
  bool evaluated = false;
  for (std::size_t k = 0; k < nr; ++k) {
    if (!dae_.only_in_discrete_updates(k)) continue;
    if (!evaluated) {
      dae_.discrete_update(t, y.data(), yp.data(), now.data());
      evaluated = true;
    }
    relations[k] = std::numeric_limits<double>::quiet_NaN();
    dae_.discrete_update(t, y.data(), yp.data(), trial.data());
    if (trial == now) active_[k] = 0;  // a NaN in trial never compares equal
    else relations[k] = held[k];
  }
  std::copy(held.begin(), held.end(), relations.begin());
}

std::string EventHandler::relation_names(const std::set<std::size_t>& relations) const {
  if (relations.empty()) return " (discrete variables only)";
  std::string names;
  const auto name = [&](VarId v) { return sys_.variables[v].name; };
  for (std::size_t k : relations) names += "\n    " + sys_.pool.to_string(dae_.relation_expression(k), name);
  return names;
}

}  // namespace lever
