// The optional heat port of dissipative parts (MSL's useHeatPort, ConditionalHeatPort in
// components/interfaces.toml): connected, the part's loss v*i arrives in the thermal network as
// heat, to 1e-9 relative; unconnected, the part sits at its parameter T and nothing else changes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

test::SignalTable run(const std::string& text) {
  test::ScratchDirectory dir;
  const std::string path = dir.file("net.toml");
  std::ofstream(path) << text;
  return test::to_signal_table(test::simulate_netlist(path));
}

// A 10 V, 1 Hz sine source driving the part in series with 2 Ohm; the part's heat port through a
// heat-flow meter to a fixed 300 K.
std::string circuit(const std::string& part, const std::string& extra_nets = "") {
  return R"(
[settings]
stop_time = 1.0
interval = 0.01
[components.src]
type = "SineVoltage"
V = 10.0
[components.R]
type = "Resistor"
R = 2.0
[components.gnd]
type = "Ground"
[components.meter]
type = "HeatFlowSensor"
[components.sink]
type = "FixedTemperature"
T = 300.0
)" + part + R"(
[connections]
in = ["src.p", "d.p"]
out = ["d.n", "R.p"]
gnd = ["R.n", "src.n", "gnd.p"]
heat = ["d.heatPort", "meter.port_a"]
sink = ["meter.port_b", "sink.port"]
)" + extra_nets;
}

void expect_loss_arrives_as_heat(const test::SignalTable& s, const std::string& what) {
  double largest = 0;
  for (std::size_t k = 0; k < s.rows(); ++k) largest = std::max(largest, std::abs(s.column("d.v")[k] * s.column("d.i")[k]));
  ASSERT_GT(largest, 0.1) << what;
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double loss = s.column("d.v")[k] * s.column("d.i")[k];
    EXPECT_NEAR(s.column("meter.Q_flow")[k], loss, 1e-9 * largest) << what << " at t = " << s.time()[k];
    EXPECT_NEAR(s.column("d.LossPower")[k], loss, 1e-9 * largest) << what;
    EXPECT_EQ(s.column("d.T_heatPort")[k], 300.0) << what;
  }
}

TEST(HeatPort, EveryDissipativePartDeliversItsLossAsHeat) {
  expect_loss_arrives_as_heat(run(circuit("[components.d]\ntype = \"Resistor\"\nR = 3.0\n")), "Resistor");
  expect_loss_arrives_as_heat(run(circuit("[components.d]\ntype = \"IdealDiode\"\nRon = 0.1\nGoff = 0.01\nVknee = 1.0\n")), "IdealDiode");
  expect_loss_arrives_as_heat(run(circuit("[components.d]\ntype = \"Diode\"\n")), "Diode");
  expect_loss_arrives_as_heat(run(circuit("[components.d]\ntype = \"IdealClosingSwitch\"\nRon = 0.5\n[components.on]\ntype = \"Constant\"\nk = 1.0\n",
                                          "c = [\"on.y\", \"d.control\"]\n")),
                              "IdealClosingSwitch");
  expect_loss_arrives_as_heat(run(circuit("[components.d]\ntype = \"VariableResistor\"\n[components.r]\ntype = \"Constant\"\nk = 4.0\n",
                                          "r = [\"r.y\", \"d.R\"]\n")),
                              "VariableResistor");
}

// 2 A through R = 5 Ohm into C = 10 J/K: T = T0 + I^2*R*t/C; with alpha the resistance follows
// the capacitor's temperature.
TEST(HeatPort, AResistorHeatsItsHeatCapacitor) {
  const std::string net = R"(
[settings]
stop_time = 2.0
interval = 0.1
rtol = 1e-10
[components.src]
type = "ConstantCurrent"
I = 2.0
[components.r]
type = "Resistor"
R = 5.0
[components.gnd]
type = "Ground"
[components.mass]
type = "HeatCapacitor"
C = 10.0
T = { start = 300.15, fixed = true }
[connections]
p = ["src.n", "r.p"]
n = ["r.n", "src.p", "gnd.p"]
heat = ["r.heatPort", "mass.port"]
)";
  const auto s = run(net);
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double t = s.time()[k];
    EXPECT_NEAR(s.column("mass.T")[k] - 300.15, 4.0 * 5.0 * t / 10.0, 1e-9 * (1 + 4.0 * t)) << t;
  }
}

TEST(HeatPort, UnconnectedTheResistorIsAtItsTemperatureParameter) {
  const auto s = run(R"(
[settings]
stop_time = 0.1
[components.src]
type = "ConstantVoltage"
V = 10.0
[components.r]
type = "Resistor"
R = 2.0
alpha = 0.01
T = 350.15
[components.gnd]
type = "Ground"
[connections]
p = ["src.p", "r.p"]
n = ["r.n", "src.n", "gnd.p"]
)");
  EXPECT_NEAR(s.column("r.i").back(), 10.0 / (2.0 * (1 + 0.01 * 50.0)), 1e-12);
  EXPECT_EQ(s.column("r.T_heatPort").back(), 350.15);
}

}  // namespace
}  // namespace lever
