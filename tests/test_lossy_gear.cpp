// LossyGear (components/rotational.toml), ratio 2 and a mesh efficiency of 0.5 both ways, between
// J1 = 1 and J2 = 1.5 kg*m^2, solved by hand.
// Rolling forward (a drives b) the gear passes eta*ratio*tau_a to b: with 10 N*m on J1 and no
// load, J2*(dw_a/2) = eta*ratio*tau_a (w_b = w_a/2), so tau_a = 0.75*dw_a, and J1*dw_a = 10 - tau_a.
// Stuck: the torque at a, sa = tau_a + tau_b/ratio, lies between what the losses can hold.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

test::SignalTable run(double drive, double load) {
  test::ScratchDirectory dir;
  const std::string path = dir.file("net.toml");
  std::ofstream(path) << R"(
[settings]
stop_time = 1.0
interval = 0.01
rtol = 1e-9
max_step = 0.01
[components.drive]
type = "Constant"
k = )" << drive << R"(
[components.load]
type = "Constant"
k = )" << load << R"(
[components.t1]
type = "TorqueSource"
[components.t2]
type = "TorqueSource"
[components.J1]
type = "Inertia"
J = 1.0
w = { start = 0.0, fixed = true }
[components.gear]
type = "LossyGear"
ratio = 2.0
eta_mf1 = { x = [0.0], y = [0.5] }
eta_mf2 = { x = [0.0], y = [0.5] }
[components.J2]
type = "Inertia"
J = 1.5
[connections]
d = ["drive.y", "t1.tau"]
l = ["load.y", "t2.tau"]
a = ["t1.flange", "J1.a"]
ga = ["J1.b", "gear.a"]
gb = ["gear.b", "J2.a"]
b = ["J2.b", "t2.flange"]
)";
  return test::to_signal_table(test::simulate_netlist(path));
}

TEST(LossyGear, RollingForwardPassesHalfThePower) {
  const auto s = run(10.0, 0.0);
  // tau_a = J2/(2*0.5*2)*dw_a = 0.75*dw_a; J1*dw_a = 10 - tau_a -> dw_a = 10/1.75
  const double dw_a = 10.0 / 1.75;
  EXPECT_NEAR(s.column("J1.w").back(), dw_a * 1.0, 1e-6 * dw_a);
  EXPECT_NEAR(s.column("J2.w").back(), dw_a / 2, 1e-6 * dw_a);
  EXPECT_EQ(s.column("gear.mode").back(), 1.0);
  // half of the power at a is lost: lossPower = 0.5*tau_a*w_a
  const std::size_t k = s.rows() / 2;
  const double tau_a = 0.75 * dw_a, w_a = s.column("gear.w_a")[k];
  EXPECT_NEAR(s.column("gear.lossPower")[k], 0.5 * tau_a * w_a, 1e-6 * tau_a * w_a);
}

TEST(LossyGear, StaysStuckWhileTheLossesHoldTheTorque) {
  // tau_a = 1, tau_b = -1.5: sa = 1 - 0.75 = 0.25 <= (1 - eta)*tau_a = 0.5: stuck
  const auto stuck = run(1.0, -1.5);
  EXPECT_NEAR(stuck.column("J1.w").back(), 0.0, 1e-12);
  EXPECT_EQ(stuck.column("gear.mode").back(), 0.0);
  // tau_b = -0.5: sa = 0.75 > 0.5: it rolls forward
  const auto rolling = run(1.0, -0.5);
  EXPECT_GT(rolling.column("J1.w").back(), 0.01);
  EXPECT_EQ(rolling.column("gear.mode").back(), 1.0);
}

}  // namespace
}  // namespace lever
