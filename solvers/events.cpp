#include "solvers/events.hpp"

#include <set>

#include "solvers/initializer.hpp"

namespace lever {
namespace {

constexpr int kMaxIterations = 50;

std::vector<VarId> pre_bases(const FlatSystem& sys, const DaeLayout& layout) {
  std::vector<VarId> out;
  for (VarId p : layout.pre_vars) out.push_back(sys.variables[p].pre_of);
  return out;
}

}  // namespace

EventHandler::EventHandler(CompiledDae& dae, const FlatSystem& sys, const DaeLayout& layout)
    : dae_(dae), sys_(sys), layout_(layout), pre_sources_(dae.outputs(pre_bases(sys, layout))) {}

void EventHandler::prepare_start(double t0) {
  dae_.set_initial(true);
  auto discrete = dae_.discrete_state();
  for (std::size_t d = 0; d < discrete.size(); ++d) discrete[d] = sys_.variables[layout_.discrete_vars[d]].start;
  auto pre = dae_.pre_state();
  for (std::size_t p = 0; p < pre.size(); ++p) pre[p] = sys_.variables[sys_.variables[layout_.pre_vars[p]].pre_of].start;
  std::vector<double> y(dae_.size()), yp(dae_.size(), 0.0), g(dae_.relation_count());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = sys_.variables[layout_.y_vars[i]].start;
  dae_.crossings(t0, y.data(), yp.data(), g.data());
  auto relations = dae_.relation_state();
  for (std::size_t k = 0; k < g.size(); ++k) relations[k] = dae_.relation_holds(k, g[k]) ? 1.0 : 0.0;
}

void EventHandler::update_pre(double t, const std::vector<double>& y, const std::vector<double>& yp) {
  auto pre = dae_.pre_state();
  if (!pre.empty()) pre_sources_.evaluate(t, y.data(), yp.data(), pre.data());
}

int EventHandler::iterate(double t, std::vector<double>& y, std::vector<double>& yp, const int* crossed) {
  ++events_;
  const std::size_t nr = dae_.relation_count();
  std::vector<double> g(nr), updated(layout_.discrete_vars.size());
  std::set<std::size_t> flipping;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    bool changed = false;
    flipping.clear();
    update_pre(t, y, yp);
    dae_.crossings(t, y.data(), yp.data(), g.data());
    auto relations = dae_.relation_state();
    for (std::size_t k = 0; k < nr; ++k) {
      // At its own root g is ~0: the crossing direction says which side the solution is going to.
      const double probe = crossed && crossed[k] ? static_cast<double>(crossed[k]) : g[k];
      const double value = dae_.relation_holds(k, probe) ? 1.0 : 0.0;
      if (value != relations[k]) {
        relations[k] = value;
        changed = true;
        flipping.insert(k);
      }
    }
    dae_.discrete_update(t, y.data(), yp.data(), updated.data());
    auto discrete = dae_.discrete_state();
    for (std::size_t d = 0; d < updated.size(); ++d)
      if (updated[d] != discrete[d]) {
        discrete[d] = updated[d];
        changed = true;
      }
    if (changed || iteration == 1) reinitialize(dae_, sys_, layout_, t, y, yp);
    if (!changed) return iteration;
  }
  std::string names;
  const auto name = [&](VarId v) { return sys_.variables[v].name; };
  for (std::size_t k : flipping) names += "\n    " + sys_.pool.to_string(dae_.relation_expression(k), name);
  throw SolverError("chattering at t = " + std::to_string(t) + " s: after " + std::to_string(kMaxIterations) +
                    " event iterations these conditions still change:" +
                    (names.empty() ? std::string(" (discrete variables only)") : names));
}

}  // namespace lever
