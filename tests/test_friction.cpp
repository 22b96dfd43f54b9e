// Friction elements against closed forms.
#include <gtest/gtest.h>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

TEST(Brake, DeceleratesAtTheSlidingTorqueThenHolds) {
  const lever::test::SignalTable sim = lever::test::to_signal_table(
      lever::test::simulate_netlist(lever::test::test_model("brake_stop.toml"), {}));
  const double J = 2, w0 = 10, torque = 0.5 * 0.2 * 100;  // mu*cgeo*fn
  const double t_stop = w0 * J / torque;                  // 2 s
  for (std::size_t k = 0; k < sim.rows(); ++k) {
    const double t = sim.time()[k];
    const double w = sim.column("wheel.w")[k];
    if (t < t_stop - 0.01) {
      EXPECT_NEAR(w, w0 - torque / J * t, 1e-6) << "t = " << t;
      EXPECT_EQ(sim.column("brake.mode")[k], 1.0) << "sliding forward at t = " << t;
    } else if (t > t_stop + 0.01) {
      EXPECT_NEAR(w, 0.0, 1e-9) << "held at t = " << t;
      EXPECT_EQ(sim.column("brake.mode")[k], 0.0) << "stuck at t = " << t;
    }
  }
}

}  // namespace
