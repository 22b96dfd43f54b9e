// libraries/vehicles/volt_drive.toml: SpinLoss and AuxPump against the Volt study's per-cycle energy split
// (volt_ev_study.txt, Table 11), recomputed here from the EPA speed traces; EVController's rules
// (study section 2.7) on constant inputs, checked against the torques the rules ask for.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

using lever::test::SignalTable;

SignalTable simulate(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return lever::test::to_signal_table(lever::test::simulate_netlist(lever::test::test_model(file), overrides));
}

double trapezoid(const std::vector<double>& t, const std::vector<double>& y) {
  double sum = 0;
  for (std::size_t k = 1; k < t.size(); ++k) sum += (t[k] - t[k - 1]) * (y[k] + y[k - 1]) / 2;
  return sum;
}

// The study's per-cycle energies [J] (Table 11) for the three EPA cycles.
struct Cycle {
  std::string name;
  double spin_loss_study;
  double aux_pump_study;
};
const std::vector<Cycle> kCycles = {{"udds", 0.51e6, 0.44e6}, {"hwfet", 1.01e6, 0.31e6}, {"us06", 0.90e6, 0.34e6}};

// Vehicle figures (data/README.md): EPA test weight, ANL dyno road load, rolling radius, final drive.
constexpr double kMass = 1757.7, kWheelRadius = 0.316, kFinalDrive = 2.64;
constexpr double kF0 = 143.46, kF1 = 1.1461 * 3.6, kF2 = 0.01185 * 3.6 * 3.6;  // N, N/(m/s), N/(m/s)^2

// The coefficients volt_drive.toml ships (docs/volt-losses.md derives them). The simulations below
// run the component with its defaults and must reproduce these integrals, so the two cannot drift.
constexpr double kC0 = 1.729, kC1 = 0.02950, kC2 = 0.0, kWEps = 0.1;
constexpr double kPBase = 211.0, kKMech = 0.0195;

// Integral of f(v, a) over the cycle, the speed linear between its 1 Hz points (a constant within
// each second), composite Simpson with `substeps` per second.
double integrate_over_cycle(const std::string& name, const std::function<double(double, double)>& f, int substeps) {
  const SignalTable csv = lever::test::read_signal_csv(lever::test::source_path("models/cycles/" + name + ".csv"));
  const std::vector<double>& t = csv.column("cycSecs");
  const std::vector<double>& v = csv.column("cycMps");
  double total = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double h = t[k] - t[k - 1], a = (v[k] - v[k - 1]) / h;
    double sum = 0;
    for (int j = 0; j <= substeps; ++j) {
      const double weight = (j == 0 || j == substeps) ? 1 : (j % 2 ? 4 : 2);
      sum += weight * f(v[k - 1] + a * h * j / substeps, a);
    }
    total += sum * h / (3 * substeps);
  }
  return total;
}

double spin_loss_energy(const std::string& cycle) {
  return integrate_over_cycle(
      cycle,
      [](double v, double) {
        const double w = v / kWheelRadius * kFinalDrive;  // transmission output (pre-final-drive) speed
        return (kC0 * std::tanh(w / kWEps) + kC1 * w + kC2 * w * std::abs(w)) * w;
      },
      40);
}

// Backward-facing: the axle torque the body needs to follow the trace, r*(m*a + road load).
double aux_pump_energy(const std::string& cycle) {
  return integrate_over_cycle(
      cycle,
      [](double v, double a) {
        const double road = kF0 * std::tanh(v / 0.01) + kF1 * v + kF2 * v * std::abs(v);
        return kPBase + kKMech * std::abs((kMass * a + road) * v);
      },
      200);
}

TEST(SpinLoss, CycleEnergiesLandWithin15PercentOfTheStudy) {
  for (const Cycle& cycle : kCycles) {
    const double expected = spin_loss_energy(cycle.name);
    EXPECT_NEAR(expected, cycle.spin_loss_study, 0.15 * cycle.spin_loss_study) << cycle.name;
    const SignalTable sim = simulate("volt_drive_losses_" + cycle.name + ".toml");
    const double simulated = trapezoid(sim.time(), sim.column("spin.P_loss"));
    EXPECT_NEAR(simulated, expected, 1e-3 * expected) << cycle.name << ": the component is the formula";
    std::cout << "[ measured ] spin loss " << cycle.name << ": " << simulated / 1e6 << " MJ (formula "
              << expected / 1e6 << ", study " << cycle.spin_loss_study / 1e6 << ")\n";
  }
}

TEST(SpinLoss, DragIsTheFormulaAndScalesWithLinePressureAndOilTemperature) {
  const SignalTable base = simulate("volt_drive_losses_udds.toml");
  for (std::size_t row = 0; row < base.rows(); ++row) {
    const double w = base.column("spin.w")[row];
    const double tau = kC0 * std::tanh(w / kWEps) + kC1 * w + kC2 * w * std::abs(w);
    EXPECT_NEAR(base.column("spin.tau")[row], tau, 1e-9 * (1 + tau)) << "t = " << base.time()[row];
    EXPECT_NEAR(base.column("spin.P_loss")[row], tau * w, 1e-9 * (1 + tau * w));
  }
  // 900 kPa and 90 C against the calibration's 600 kPa and 70 C, with the shipped slopes.
  const SignalTable changed = simulate("volt_drive_losses_udds.toml", {"spin.p_line=900 kPa", "spin.T_oil=90 C"});
  const double factor = (1 + 2.5e-7 * 300e3) * std::exp(-0.02 * 20.0);
  EXPECT_NEAR(trapezoid(changed.time(), changed.column("spin.P_loss")),
              factor * trapezoid(base.time(), base.column("spin.P_loss")), 1e-9 * factor * 0.51e6);
}

TEST(AuxPump, CycleEnergiesLandWithin15PercentOfTheStudy) {
  for (const Cycle& cycle : kCycles) {
    const double expected = aux_pump_energy(cycle.name);
    EXPECT_NEAR(expected, cycle.aux_pump_study, 0.15 * cycle.aux_pump_study) << cycle.name;
    // Simulated, the pump sees the PI driver's request rather than the backward-facing torque.
    const SignalTable sim = simulate("volt_drive_losses_" + cycle.name + ".toml");
    const double drawn = trapezoid(sim.time(), sim.column("pump.P_elec"));
    EXPECT_NEAR(drawn, expected, 0.01 * expected) << cycle.name;
    EXPECT_NEAR(drawn, trapezoid(sim.time(), sim.column("pump.P_demand")), 1e-5 * drawn)
        << cycle.name << ": at 360 V the start-up guard takes nothing";
    std::cout << "[ measured ] aux pump " << cycle.name << ": " << drawn / 1e6 << " MJ (formula " << expected / 1e6
              << ", study " << cycle.aux_pump_study / 1e6 << ")\n";
  }
}

// volt_drive_controller_rules.toml: ratios 7 (MGA) and 8 (MGB); request ramps -3000..3000 N*m.
constexpr double kRatioA = 7.0, kRatioB = 8.0;
constexpr double kTol = 1e-9;

struct Commands {
  double request, tau_a, tau_b, brake, mode;
};
std::vector<Commands> commands(const SignalTable& sim, const std::string& controller) {
  std::vector<Commands> rows;
  for (std::size_t row = 0; row < sim.rows(); ++row)
    rows.push_back({sim.column("request.y")[row], sim.column(controller + ".tau_A")[row],
                    sim.column(controller + ".tau_B")[row], sim.column(controller + ".tau_brake")[row],
                    sim.column(controller + ".mode")[row]});
  return rows;
}

TEST(EVController, BelowFifteenKphBothMotorsShareOneToNine) {
  const SignalTable sim = simulate("volt_drive_controller_rules.toml");
  for (const Commands& c : commands(sim, "slow")) {
    EXPECT_EQ(c.mode, 2.0);
    EXPECT_NEAR(9 * c.tau_a, c.tau_b, kTol * 3000);
    EXPECT_NEAR(kRatioA * c.tau_a + kRatioB * c.tau_b, std::max(c.request, -1500.0), kTol * 3000)
        << "reflected torques are the request (regen clipped at 1500 N*m)";
  }
}

TEST(EVController, AboveFifteenKphMgbAloneWithinItsLimit) {
  const SignalTable sim = simulate("volt_drive_controller_rules.toml");
  int checked = 0;
  for (const Commands& c : commands(sim, "fast")) {
    const double machines = std::max(c.request, -1000.0);
    if (std::abs(machines) >= 1600 - 1) continue;  // MGB's 200 N*m is 1600 N*m at the axle
    EXPECT_EQ(c.mode, 1.0) << "request " << c.request;
    EXPECT_EQ(c.tau_a, 0.0) << "request " << c.request;
    EXPECT_NEAR(kRatioB * c.tau_b, machines, kTol * 3000);
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST(EVController, BeyondMgbsLimitMgaSuppliesExactlyTheRemainder) {
  const SignalTable sim = simulate("volt_drive_controller_rules.toml");
  int checked = 0;
  for (const std::string controller : {"fast", "fast_regen"}) {
    const double regen_limit = controller == "fast" ? 1000 : 2500;
    for (const Commands& c : commands(sim, controller)) {
      const double machines = std::max(c.request, -regen_limit);
      if (std::abs(machines) <= 1600 + 1) continue;
      EXPECT_EQ(c.mode, 2.0) << controller << " request " << c.request;
      EXPECT_NEAR(c.tau_b, machines > 0 ? 200.0 : -200.0, kTol * 3000);
      EXPECT_NEAR(c.tau_a, (machines - (machines > 0 ? 1600.0 : -1600.0)) / kRatioA, kTol * 3000);
      ++checked;
    }
  }
  EXPECT_GT(checked, 400) << "both traction (fast) and regen beyond MGB (fast_regen) are covered";
}

TEST(EVController, BrakingBeyondRegenGoesToTheFrictionBrakes) {
  const SignalTable sim = simulate("volt_drive_controller_rules.toml");
  for (const std::string controller : {"slow", "fast", "fast_regen"}) {
    const double regen_limit = controller == "slow" ? 1500 : controller == "fast" ? 1000 : 2500;
    for (const Commands& c : commands(sim, controller)) {
      EXPECT_NEAR(c.brake, std::max(0.0, -c.request - regen_limit), kTol * 3000) << controller;
      // Whatever the split, machines plus brakes deliver the request at the axle.
      EXPECT_NEAR(kRatioA * c.tau_a + kRatioB * c.tau_b - c.brake, c.request, kTol * 3000) << controller;
    }
  }
}

// The mode integrals against the EV2 time the ramp implies: 10 s at 10 km/h; at 50 km/h EV2 while
// the machines' share exceeds 1600 N*m: request above 1600 (1400/6000 of 10 s), and for fast_regen
// also below -1600.
TEST(EVController, TwoMotorTimeMatchesTheRamp) {
  const SignalTable sim = simulate("volt_drive_controller_rules.toml");
  const double duration = sim.time().back();
  const auto ev2_time = [&](const std::string& integrator) { return sim.column(integrator + ".y").back() - duration; };
  EXPECT_NEAR(ev2_time("mode_time_slow"), 10.0, 1e-6);
  EXPECT_NEAR(ev2_time("mode_time_fast"), 1400.0 / 6000 * 10, 1e-3);
  EXPECT_NEAR(ev2_time("mode_time_fast_regen"), 2 * 1400.0 / 6000 * 10, 1e-3);
}

TEST(EVController, SwitchesAtFifteenKphWithHalfKphHysteresis) {
  const SignalTable sim = simulate("volt_drive_controller_hysteresis.toml");
  const std::vector<double>& mode = sim.column("controller.mode");
  std::vector<double> v_kph;
  for (double v : sim.column("controller.v")) v_kph.push_back(v * 3.6);
  int switches = 0;
  for (std::size_t row = 1; row < sim.rows(); ++row) {
    if (v_kph[row] < 14.5) {
      EXPECT_EQ(mode[row], 2.0) << "t = " << sim.time()[row];
    }
    if (v_kph[row] > 15.5) {
      EXPECT_EQ(mode[row], 1.0) << "t = " << sim.time()[row];
    }
    if (mode[row] == mode[row - 1]) continue;
    ++switches;
    // 0.01 s samples of a speed changing at most 1.6 km/h per s: the crossing lies within 0.02 km/h.
    EXPECT_NEAR(v_kph[row], mode[row] == 1.0 ? 15.5 : 14.5, 0.02) << "t = " << sim.time()[row];
  }
  EXPECT_EQ(switches, 4) << "two up and two down in 40 s";
}

}  // namespace
