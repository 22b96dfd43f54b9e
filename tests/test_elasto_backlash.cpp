// ElastoBacklash (components/rotational.toml): an inertia J flying at w0 through the gap of a
// backlash b to the housing meets no torque until |phi_rel| = b/2 (t = b/(2*w0) from the middle);
// with d = 0 the spring returns it at -w0 (the contact is elastic: energy conserved); with d > 0
// it comes back slower, and the element never pulls (tau >= 0 on the positive side).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

test::SignalTable fly(double d) {
  test::ScratchDirectory dir;
  const std::string path = dir.file("net.toml");
  std::ofstream(path) << R"(
[settings]
stop_time = 0.3
interval = 0.001
rtol = 1e-9
[components.housing]
type = "Fixed"
[components.gap]
type = "ElastoBacklash"
c = 1e4
d = )" << d << R"(
b = 0.2
[components.body]
type = "Inertia"
J = 1.0
w = { start = 1.0, fixed = true }
[connections]
a = ["housing.flange", "gap.a"]
b = ["gap.b", "body.a"]
)";
  return test::to_signal_table(test::simulate_netlist(path));
}

double at(const test::SignalTable& s, const std::string& name, double t) {
  return test::interpolate(s.time(), s.column(name), t);
}

TEST(ElastoBacklash, FreeFlightThroughTheGapThenAnElasticBounce) {
  const auto s = fly(0.0);
  // in the gap until t = 0.1 s
  EXPECT_NEAR(at(s, "body.w", 0.05), 1.0, 1e-9);
  EXPECT_NEAR(at(s, "gap.tau", 0.099), 0.0, 1e-12);
  EXPECT_NEAR(at(s, "gap.phi_rel", 0.099), 0.099, 1e-7);
  // contact lasts half a period pi*sqrt(J/c) = 31.4 ms; then back through the gap at -w0
  EXPECT_NEAR(at(s, "body.w", 0.2), -1.0, 1e-6);
  EXPECT_NEAR(at(s, "gap.phi_rel", 0.2), 0.1 - (0.2 - 0.1 - M_PI * std::sqrt(1.0 / 1e4)), 1e-5);
}

TEST(ElastoBacklash, TheDamperSlowsTheReboundButNeverPulls) {
  const auto s = fly(20.0);
  const double back = at(s, "body.w", 0.2);
  EXPECT_LT(back, -0.5);
  EXPECT_GT(back, -1.0) << "the damper takes energy";
  for (std::size_t k = 0; k < s.rows(); ++k)
    if (s.column("gap.phi_rel")[k] > 0.1) EXPECT_GE(s.column("gap.tau")[k], -1e-9) << "t = " << s.time()[k];
}

}  // namespace
}  // namespace lever
