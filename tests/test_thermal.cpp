// The thermal components (components/thermal.toml) against closed-form solutions of small networks
// derived here by hand: a heat capacitor C exchanging heat with a fixed temperature through a
// conductance G relaxes as T = Ta + (T0 - Ta)*exp(-G*t/C), whichever element supplies G.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

constexpr double kC = 15.0, kT0 = 373.15, kTa = 293.15;

test::SignalTable run(const std::string& components, const std::string& connections, double stop = 2.0) {
  test::ScratchDirectory dir;
  const std::string path = dir.file("net.toml");
  std::ofstream(path) << "[settings]\nstop_time = " << stop << "\ninterval = 0.05\nrtol = 1e-8\n\n"
                      << "[components.mass]\ntype = \"HeatCapacitor\"\nC = " << kC << "\nT = { start = " << kT0
                      << ", fixed = true }\n\n"
                      << components << "\n[connections]\n"
                      << connections;
  return test::to_signal_table(test::simulate_netlist(path));
}

double at(const test::SignalTable& s, const std::string& name, double t) {
  return test::interpolate(s.time(), s.column(name), t);
}

void expect_relaxation(const test::SignalTable& s, double G, const std::string& flow) {
  for (double t : {0.25, 1.0, 2.0}) {
    const double T = kTa + (kT0 - kTa) * std::exp(-G * t / kC);
    EXPECT_NEAR(at(s, "mass.T", t), T, 1e-6 * T) << "t = " << t;
    EXPECT_NEAR(at(s, flow, t), G * (T - kTa), 1e-5 * G * (kT0 - kTa)) << flow << " at t = " << t;
  }
}

const std::string kAmbient = "[components.ambient]\ntype = \"FixedTemperature\"\nT = 293.15\n";

TEST(Thermal, ConductorRelaxesACapacitorExponentially) {
  const auto s = run(kAmbient + "[components.c]\ntype = \"ThermalConductor\"\nG = 10.0\n",
                     "a = [\"mass.port\", \"c.port_a\"]\nb = [\"c.port_b\", \"ambient.port\"]\n");
  expect_relaxation(s, 10.0, "c.Q_flow");
  EXPECT_NEAR(at(s, "c.dT", 1.0), at(s, "mass.T", 1.0) - kTa, 1e-9);
}

TEST(Thermal, ResistorIsTheInverseConductance) {
  const auto s = run(kAmbient + "[components.r]\ntype = \"ThermalResistor\"\nR = 0.2\n",
                     "a = [\"mass.port\", \"r.port_a\"]\nb = [\"r.port_b\", \"ambient.port\"]\n");
  expect_relaxation(s, 5.0, "r.Q_flow");
}

TEST(Thermal, ConvectionTakesItsConductanceFromTheInput) {
  const auto s = run(kAmbient + "[components.h]\ntype = \"Convection\"\n[components.gc]\ntype = \"Constant\"\nk = 7.5\n",
                     "a = [\"mass.port\", \"h.solid\"]\nb = [\"h.fluid\", \"ambient.port\"]\ng = [\"gc.y\", \"h.Gc\"]\n");
  expect_relaxation(s, 7.5, "h.Q_flow");
}

TEST(Thermal, HeatFlowSensorInSeriesReadsTheConductorsFlow) {
  const auto s = run(kAmbient + "[components.c]\ntype = \"ThermalConductor\"\nG = 10.0\n[components.q]\ntype = \"HeatFlowSensor\"\n"
                                "[components.t]\ntype = \"TemperatureSensor\"\n",
                     "a = [\"mass.port\", \"q.port_a\", \"t.port\"]\nm = [\"q.port_b\", \"c.port_a\"]\nb = [\"c.port_b\", \"ambient.port\"]\n");
  expect_relaxation(s, 10.0, "q.Q_flow");
  for (double t : {0.5, 1.5}) EXPECT_NEAR(at(s, "t.T", t), at(s, "mass.T", t), 1e-12);
}

// C*dT/dt = -Gr*sigma*T^4 toward 0 K: T = (T0^-3 + 3*Gr*sigma*t/C)^(-1/3).
TEST(Thermal, BodyRadiationToAbsoluteZeroFollowsTheQuarticLaw) {
  const double Gr = 0.5, sigma = 5.670374419e-8;
  const auto s = run("[components.sky]\ntype = \"FixedTemperature\"\nT = 0.0\n[components.rad]\ntype = \"BodyRadiation\"\nGr = 0.5\n",
                     "a = [\"mass.port\", \"rad.port_a\"]\nb = [\"rad.port_b\", \"sky.port\"]\n", 200.0);
  for (double t : {10.0, 100.0, 200.0}) {
    const double T = std::pow(std::pow(kT0, -3) + 3 * Gr * sigma * t / kC, -1.0 / 3);
    EXPECT_NEAR(at(s, "mass.T", t), T, 1e-6 * T) << "t = " << t;
  }
}

TEST(Thermal, FixedHeatFlowHeatsLinearly) {
  const auto s = run("[components.heater]\ntype = \"FixedHeatFlow\"\nQ_flow = 30.0\n", "a = [\"mass.port\", \"heater.port\"]\n");
  for (double t : {0.5, 2.0}) EXPECT_NEAR(at(s, "mass.T", t), kT0 + 30.0 * t / kC, 1e-9 * kT0);
  EXPECT_NEAR(at(s, "mass.der_T", 1.0), 2.0, 1e-9);
}

// Q*(1 + alpha*(T - Tref)) into C: T - Tref + 1/alpha grows as exp(Q*alpha*t/C).
TEST(Thermal, PrescribedHeatFlowWithATemperatureCoefficient) {
  const double Q = 30.0, alpha = 0.01, Tref = 293.15;
  const auto s = run("[components.q]\ntype = \"Constant\"\nk = 30.0\n[components.heater]\ntype = \"PrescribedHeatFlow\"\nalpha = 0.01\n",
                     "a = [\"mass.port\", \"heater.port\"]\nq = [\"q.y\", \"heater.Q_flow\"]\n");
  for (double t : {0.5, 2.0}) {
    const double T = Tref - 1 / alpha + (kT0 - Tref + 1 / alpha) * std::exp(Q * alpha * t / kC);
    EXPECT_NEAR(at(s, "mass.T", t), T, 1e-7 * T) << "t = " << t;
  }
}

TEST(Thermal, PrescribedTemperatureFollowsItsInput) {
  const auto s = run("[components.T]\ntype = \"Constant\"\nk = 293.15\n[components.source]\ntype = \"PrescribedTemperature\"\n"
                     "[components.c]\ntype = \"ThermalConductor\"\nG = 10.0\n",
                     "a = [\"mass.port\", \"c.port_a\"]\nb = [\"c.port_b\", \"source.port\"]\nt = [\"T.y\", \"source.T\"]\n");
  expect_relaxation(s, 10.0, "c.Q_flow");
}

}  // namespace
}  // namespace lever
