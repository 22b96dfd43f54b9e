// The zero-phase low-pass a column map's `lowpass` asks for (diagnose/lowpass.hpp), against the
// continuous filter's analytic answers: a first-order low-pass run forward and then backward
// over a unit step at t0 is 0.5*exp(-(t0-t)/tau) before it and 1 - 0.5*exp(-(t-t0)/tau) after.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "diagnose/lowpass.hpp"

namespace {

using lever::diagnose::zero_phase_lowpass;

std::vector<double> grid(double dt, double end) {
  std::vector<double> t;
  for (int k = 0; k * dt <= end + 1e-9; ++k) t.push_back(k * dt);
  return t;
}

TEST(Lowpass, AStepIsSmoothedSymmetricallyWithoutLag) {
  constexpr double kTau = 2.0, kStep = 50.0;
  const std::vector<double> t = grid(0.01, 100.0);
  std::vector<double> x;
  for (double time : t) x.push_back(time >= kStep ? 1.0 : 0.0);
  const std::vector<double> y = zero_phase_lowpass(t, x, kTau);
  for (double s : {0.5, 2.0, 6.0}) {
    const std::size_t before = std::lround((kStep - s) / 0.01), after = std::lround((kStep + s) / 0.01);
    EXPECT_NEAR(y[before], 0.5 * std::exp(-s / kTau), 5e-3) << s;
    EXPECT_NEAR(y[after], 1.0 - 0.5 * std::exp(-s / kTau), 5e-3) << s;
  }
  EXPECT_NEAR(y.front(), 0.0, 1e-9);  // far from the step: the input itself
  EXPECT_NEAR(y.back(), 1.0, 1e-9);
}

TEST(Lowpass, AConstantAndARampAwayFromTheEndsPassUnchanged) {
  const std::vector<double> t = grid(0.1, 200.0);
  std::vector<double> constant(t.size(), 3.5), ramp;
  for (double time : t) ramp.push_back(0.02 * time);
  for (double v : zero_phase_lowpass(t, constant, 10.0)) EXPECT_NEAR(v, 3.5, 1e-12);
  const std::vector<double> y = zero_phase_lowpass(t, ramp, 5.0);
  // forward lags a ramp by tau, backward leads it by tau: together no lag, in the middle
  EXPECT_NEAR(y[1000], ramp[1000], 1e-3 * 0.02 * 5.0);
}

TEST(Lowpass, MissingSamplesStayMissingAndTheStateIsCarriedAcrossThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> t = {0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<double> y = zero_phase_lowpass(t, {2.0, 2.0, nan, 2.0, 2.0}, 1.0);
  EXPECT_TRUE(std::isnan(y[2]));
  for (std::size_t k : {0u, 1u, 3u, 4u}) EXPECT_DOUBLE_EQ(y[k], 2.0);
  // unevenly spaced: the exact step 1 - exp(-dt/tau) for each gap
  const std::vector<double> two = zero_phase_lowpass({0.0, 1.0}, {0.0, 1.0}, 1.0);
  const double a = 1.0 - std::exp(-1.0);
  EXPECT_NEAR(two[1], a, 1e-12);                    // backward pass starts at the last sample
  EXPECT_NEAR(two[0], a * (1.0 - a), 1e-12);        // and pulls the first (0 forward) towards it
}

}  // namespace
