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

namespace {

TEST(InspectConstraints, ListsToothForceAndClutchTorqueWithTheirEquations) {
  const auto run = lever::test::run_lever({"inspect", lever::test::test_model("planetary_locked_clutch.toml"), "--constraints"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("constraint forces (2)"), std::string::npos) << run.out;
  // The planetary's tooth force with the three lever equations that define it.
  EXPECT_NE(run.out.find("gear.F [N*m]"), std::string::npos) << run.out;
  for (const char* equation : {"sun.tau = F", "ring.tau = ratio*F", "carrier.tau = -(1 + ratio)*F"})
    EXPECT_NE(run.out.find(equation), std::string::npos) << equation << "\n" << run.out;
  // The clutch torque, which is the locked torque sa while stuck.
  EXPECT_NE(run.out.find("lockup.tau [N*m]"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("tau = if locked then sa"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("rotational.toml:"), std::string::npos) << "equations carry their file and line";
}

}  // namespace
