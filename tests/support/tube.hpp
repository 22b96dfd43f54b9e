// The Modelica regression tube: a simulated signal passes when it stays within
// 2e-3 * (range of the reference signal) + 1e-6 of the reference at every reference time.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>

#include "tests/support/signal_table.hpp"

namespace lever::test {

// Tube half-width: a fraction of the reference signal's range plus a floor for signals near zero.
inline constexpr double kTubeRelative = 2e-3;
inline constexpr double kTubeAbsolute = 1e-6;

struct WorstPoint {
  double ratio = 0;  // |sim - ref| / tube half-width: inside while <= 1
  double time = 0, simulated = 0, expected = 0, tube = 0;
};

inline WorstPoint worst_point(const SignalTable& ref, const SignalTable& sim, const std::string& name) {
  const std::vector<double>& values = ref.column(name);
  const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
  const double tube = kTubeRelative * (*highest - *lowest) + kTubeAbsolute;
  WorstPoint worst;
  for (std::size_t row = 0; row < ref.rows(); ++row) {
    const double t = ref.time()[row];
    const double simulated = lever::test::interpolate(sim.time(), sim.column(name), t);
    const double ratio = std::abs(simulated - values[row]) / tube;
    if (ratio >= worst.ratio) worst = {ratio, t, simulated, values[row], tube};
  }
  return worst;
}

}  // namespace lever::test
