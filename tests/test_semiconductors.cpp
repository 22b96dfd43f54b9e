// Diodes, switches, the variable resistor and the sine source (components/electrical.toml) in
// series circuits solved by hand: a source Vs, the element, a resistor R to ground.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

constexpr double kPi = std::numbers::pi;

test::SignalTable run(const std::string& text) {
  test::ScratchDirectory dir;
  const std::string path = dir.file("net.toml");
  std::ofstream(path) << text;
  return test::to_signal_table(test::simulate_netlist(path));
}

double at(const test::SignalTable& s, const std::string& name, double t) {
  return test::interpolate(s.time(), s.column(name), t);
}

// Vs = 10*sin(2*pi*t) -> d -> R = 2 Ohm -> ground.
std::string series(const std::string& element) {
  return R"(
[settings]
stop_time = 1.0
interval = 0.01
rtol = 1e-8
[components.src]
type = "SineVoltage"
V = 10.0
f = 1.0
[components.R]
type = "Resistor"
R = 2.0
[components.gnd]
type = "Ground"
)" + element + R"(
[connections]
in = ["src.p", "d.p"]
out = ["d.n", "R.p"]
gnd = ["R.n", "src.n", "gnd.p"]
)";
}

// Blocking: i = Goff*v_d, Vs = v_d + R*i. Conducting (MSL's characteristic runs through the knee
// point on both lines): v_d = Ron*(i - Goff*Vknee) + Vknee. The knee s = 0 is at v_d = Vknee,
// i = Goff*Vknee, that is Vs = Vknee*(1 + R*Goff).
TEST(IdealDiode, FollowsItsTwoLinesAroundTheKnee) {
  const double Ron = 0.1, Goff = 0.05, Vknee = 3.0, R = 2.0;
  const auto s = run(series("[components.d]\ntype = \"IdealDiode\"\nRon = 0.1\nGoff = 0.05\nVknee = 3.0\n"));
  int on = 0, off = 0;
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double t = s.time()[k], Vs = 10 * std::sin(2 * kPi * t);
    const bool conducting = Vs > Vknee * (1 + R * Goff);
    const double i = conducting ? (Vs - Vknee + Ron * Goff * Vknee) / (R + Ron) : Goff * Vs / (1 + R * Goff);
    if (std::abs(Vs - Vknee * (1 + R * Goff)) < 0.05) continue;  // the output row may straddle the switch
    (conducting ? on : off)++;
    EXPECT_NEAR(s.column("d.i")[k], i, 1e-6) << "t = " << t;
    EXPECT_NEAR(s.column("d.LossPower")[k], s.column("d.v")[k] * i, 1e-5) << "t = " << t;
  }
  EXPECT_GT(on, 10);
  EXPECT_GT(off, 10);
}

TEST(IdealDiode, TheTotallyIdealDiodeBlocksAndShorts) {
  const auto s = run(series("[components.d]\ntype = \"IdealDiode\"\nRon = 0.0\nGoff = 0.0\n"));
  for (double t : {0.1, 0.3, 0.6, 0.9}) {
    const double Vs = 10 * std::sin(2 * kPi * t);
    EXPECT_NEAR(at(s, "d.i", t), std::max(Vs, 0.0) / 2.0, 1e-6) << t;
    EXPECT_NEAR(at(s, "d.v", t), std::min(Vs, 0.0), 1e-6) << t;
  }
}

// Exponential diode at a constant 1 V through 2 Ohm: i = Ids*(exp(v/Vt) - 1) + v/Rp and
// 1 = v + 2*i, solved here by bisection.
TEST(Diode, ExponentialCharacteristicAtAnOperatingPoint) {
  const std::string net = R"(
[settings]
stop_time = 0.1
[components.src]
type = "ConstantVoltage"
V = 1.0
[components.d]
type = "Diode"
Ids = 1e-6
Vt = 0.04
[components.R]
type = "Resistor"
R = 2.0
[components.gnd]
type = "Ground"
[connections]
in = ["src.p", "d.p"]
out = ["d.n", "R.p"]
gnd = ["R.n", "src.n", "gnd.p"]
)";
  const auto s = run(net);
  const auto current = [](double v) { return 1e-6 * (std::exp(v / 0.04) - 1) + v / 1e8; };
  double lo = 0, hi = 1;
  for (int k = 0; k < 200; ++k) {
    const double mid = (lo + hi) / 2;
    (mid + 2 * current(mid) > 1 ? hi : lo) = mid;
  }
  EXPECT_NEAR(s.column("d.v").back(), lo, 1e-7);
  EXPECT_NEAR(s.column("d.i").back(), current(lo), 1e-7);
}

TEST(Diode, TheExponentialContinuesLinearlyBeyondMaxexp) {
  const std::string net = series("[components.d]\ntype = \"Diode\"\nIds = 1e-6\nVt = 0.04\nMaxexp = 5.0\nR = 1e3\n");
  const auto s = run(net);
  // reverse: far below -Maxexp*Vt the current is exp(-5)*(1 + v/Vt + 5)*Ids - Ids + v/R
  const double v = at(s, "d.v", 0.75), i = at(s, "d.i", 0.75);
  EXPECT_NEAR(i, 1e-6 * (std::exp(-5.0) * (1 + v / 0.04 + 5) - 1) + v / 1e3, 1e-9);
}

std::string switched(const std::string& type, const std::string& extra = "") {
  return R"(
[settings]
stop_time = 1.0
interval = 0.01
[components.src]
type = "ConstantVoltage"
V = 10.0
[components.R]
type = "Resistor"
R = 2.0
[components.gnd]
type = "Ground"
[components.step]
type = "Step"
start_time = 0.5
[components.d]
type = ")" + type + "\"\nRon = 0.01\nGoff = 0.001\n" + extra + R"(
[connections]
in = ["src.p", "d.p"]
out = ["d.n", "R.p"]
gnd = ["R.n", "src.n", "gnd.p"]
)";
}

// Closed: i = V/(R + Ron); open: i = Goff*V/(1 + R*Goff).
constexpr double kClosed = 10.0 / 2.01, kOpen = 0.001 * 10.0 / 1.002;

TEST(IdealSwitch, ClosingSwitchClosesWithItsControl) {
  const auto s = run(switched("IdealClosingSwitch") + "c = [\"step.y\", \"d.control\"]\n");
  EXPECT_NEAR(at(s, "d.i", 0.25), kOpen, 1e-9);
  EXPECT_NEAR(at(s, "d.i", 0.75), kClosed, 1e-9);
}

TEST(IdealSwitch, OpeningSwitchOpensWithItsControl) {
  const auto s = run(switched("IdealOpeningSwitch") + "c = [\"step.y\", \"d.control\"]\n");
  EXPECT_NEAR(at(s, "d.i", 0.25), kClosed, 1e-9);
  EXPECT_NEAR(at(s, "d.i", 0.75), kOpen, 1e-9);
  EXPECT_NEAR(at(s, "d.LossPower", 0.25), 0.01 * kClosed * kClosed, 1e-9);
}

TEST(IdealSwitch, ControlledSwitchesReadTheirControlPinsPotential) {
  const std::string control = "[components.ctl]\ntype = \"SignalVoltage\"\n";
  const std::string nets = "c = [\"step.y\", \"ctl.v_ref\"]\nk = [\"ctl.p\", \"d.control\"]\nkg = [\"ctl.n\", \"gnd.p\"]\n";
  const auto opening = run(switched("ControlledIdealOpeningSwitch", "level = 0.5\n" + control) + nets);
  EXPECT_NEAR(at(opening, "d.i", 0.25), kClosed, 1e-9);
  EXPECT_NEAR(at(opening, "d.i", 0.75), kOpen, 1e-9);
  EXPECT_NEAR(at(opening, "ctl.i", 0.75), 0.0, 1e-12) << "no current into the control pin";
  const auto closing = run(switched("ControlledIdealClosingSwitch", "level = 0.5\n" + control) + nets);
  EXPECT_NEAR(at(closing, "d.i", 0.25), kOpen, 1e-9);
  EXPECT_NEAR(at(closing, "d.i", 0.75), kClosed, 1e-9);
}

TEST(VariableResistor, OhmsLawWithTheResistanceOfItsInput) {
  const std::string net = R"(
[settings]
stop_time = 1.0
interval = 0.01
[components.src]
type = "ConstantVoltage"
V = 10.0
[components.Rin]
type = "Ramp"
offset = 1.0
height = 4.0
duration = 1.0
[components.r]
type = "VariableResistor"
alpha = 0.004
T = 350.15
[components.gnd]
type = "Ground"
[connections]
in = ["src.p", "r.p"]
gnd = ["r.n", "src.n", "gnd.p"]
ctl = ["Rin.y", "r.R"]
)";
  const auto s = run(net);
  for (double t : {0.0, 0.5, 1.0}) {
    const double R = (1 + 4 * t) * (1 + 0.004 * 50.0);
    EXPECT_NEAR(at(s, "r.i", t), 10.0 / R, 1e-6 * 10.0 / R) << t;
    EXPECT_NEAR(at(s, "r.LossPower", t), 100.0 / R, 1e-6 * 100.0 / R) << t;
  }
}

TEST(SineVoltage, OffsetPhaseAndStartTimeAreMsls) {
  const std::string net = R"(
[settings]
stop_time = 1.0
interval = 0.01
[components.src]
type = "SineVoltage"
V = 2.0
f = 3.0
phase = 0.5
offset = 1.0
startTime = 0.2
[components.R]
type = "Resistor"
[components.gnd]
type = "Ground"
[connections]
p = ["src.p", "R.p"]
gnd = ["R.n", "src.n", "gnd.p"]
)";
  const auto s = run(net);
  EXPECT_NEAR(at(s, "src.v", 0.1), 1.0, 1e-12);
  for (double t : {0.3, 0.55, 0.9}) EXPECT_NEAR(at(s, "src.v", t), 1 + 2 * std::sin(2 * kPi * 3 * (t - 0.2) + 0.5), 1e-5) << t;
}

}  // namespace
}  // namespace lever
