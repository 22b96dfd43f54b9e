// Discrete signals (a friction element's mode and start flags) against a Modelica reference: they
// must equal it except within one output interval of one of the reference's own switches (the
// switch instant itself is not on the output grid), and every switch of the reference must happen.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/support/signal_table.hpp"

namespace lever::test {

inline bool is_discrete_signal(const std::string& name) {
  return name.find(".mode") != std::string::npos || name.find(".start") != std::string::npos;
}

// Times at which the signal changes value (the later row of each change).
inline std::vector<double> switch_times(const SignalTable& table, const std::string& name) {
  std::vector<double> out;
  const auto& v = table.column(name);
  for (std::size_t k = 1; k < v.size(); ++k)
    if (v[k] != v[k - 1]) out.push_back(table.time()[k]);
  return out;
}

inline void expect_modes_equal_away_from_switches(const SignalTable& ref, const SignalTable& sim, double interval) {
  for (std::size_t c = 1; c < ref.names.size(); ++c) {
    const std::string& name = ref.names[c];
    if (!is_discrete_signal(name)) continue;
    ASSERT_TRUE(sim.has(name)) << name;
    const std::vector<double> switches = switch_times(ref, name);
    const auto& ref_values = ref.column(name);
    const auto& sim_values = sim.column(name);
    for (std::size_t k = 0; k < ref.rows(); ++k) {
      const double t = ref.time()[k];
      const auto at = std::lower_bound(sim.time().begin(), sim.time().end(), t - 1e-9);
      if (at == sim.time().end() || std::abs(*at - t) > 1e-9) continue;  // an event row of the reference
      const double simulated = sim_values[static_cast<std::size_t>(at - sim.time().begin())];
      if (simulated == ref_values[k]) continue;
      const bool near_switch =
          std::any_of(switches.begin(), switches.end(), [&](double s) { return std::abs(s - t) <= interval + 1e-12; });
      EXPECT_TRUE(near_switch) << name << " = " << simulated << " but the reference has " << ref_values[k] << " at t = " << t
                               << ", away from any reference switch";
    }
  }
}

inline void expect_every_reference_switch(const SignalTable& ref, const SignalTable& sim, const std::string& name,
                                          double interval) {
  const std::vector<double> ref_switches = switch_times(ref, name);
  const std::vector<double> sim_switches = switch_times(sim, name);
  for (double s : ref_switches) {
    const bool found = std::any_of(sim_switches.begin(), sim_switches.end(), [&](double x) { return std::abs(x - s) <= 2 * interval; });
    EXPECT_TRUE(found) << name << " switches at " << s << " in the reference but not in lever";
  }
}

}  // namespace lever::test
