// libraries/effects/candidates.toml: the candidate physics of `lever diagnose` (issue 5), each in a small
// netlist (tests/models/candidate_*.toml) against an answer computed here: an RK4 solution, the
// constant-power current law, the switching instants of a known temperature ramp, a force balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

using lever::test::SignalTable;

SignalTable simulate(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return lever::test::to_signal_table(lever::test::simulate_netlist(lever::test::test_model(file), overrides));
}

// candidate_drag_torque.toml's values.
constexpr double kJ = 0.5, kC0 = 2.0, kC1 = 0.05, kC2 = 1e-3, kWEps = 0.1, kW0 = 100.0;

double drag(double w) { return kC0 * std::tanh(w / kWEps) + kC1 * w + kC2 * w * std::abs(w); }

// Classic RK4 on J*dw/dt = -drag(w) from w0 to t with step dt.
double rk4_speed(double t_end, double dt) {
  double t = 0, w = kW0;
  const auto f = [](double w) { return -drag(w) / kJ; };
  while (t < t_end - 1e-15) {
    const double h = std::min(dt, t_end - t);
    const double k1 = f(w), k2 = f(w + h / 2 * k1), k3 = f(w + h / 2 * k2), k4 = f(w + h * k3);
    w += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
  }
  return w;
}

TEST(DragTorque, DeceleratesAFreeInertiaAsTheDragLawIntegrates) {
  const SignalTable sim = simulate("candidate_drag_torque.toml");
  const std::vector<double>& w = sim.column("rotor.w");
  ASSERT_GT(sim.rows(), 100u);
  EXPECT_LT(w.back(), 1e-6) << "the drag stops the inertia within 20 s";
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    EXPECT_NEAR(w[row], rk4_speed(t, 1e-4), 1e-6 * kW0) << "t = " << t;
    // The torque accelerating the flange is minus the drag; the loss is the drag times the speed.
    EXPECT_NEAR(sim.column("drag.tau")[row], -drag(w[row]), 1e-9 * drag(kW0)) << "t = " << t;
    EXPECT_NEAR(sim.column("drag.P_loss")[row], drag(w[row]) * w[row], 1e-9 * drag(kW0) * kW0) << "t = " << t;
    EXPECT_GE(sim.column("drag.P_loss")[row], 0.0) << "t = " << t;
  }
  // Without the drag the inertia keeps its speed (the default parameters add no effect).
  const SignalTable none = simulate("candidate_drag_torque.toml", {"drag.c0=0", "drag.c1=0", "drag.c2=0"});
  EXPECT_EQ(none.column("rotor.w").back(), kW0);
}

TEST(ConstantLoad, DrawsItsPowerFromA360VoltBus) {
  const double P = 500.0, v = 360.0;
  {
    // v_guard = 1 V (the default): i = P*v/(v^2 + 1), a relative deficit of 1/(v^2 + 1) = 7.7e-6.
    const SignalTable sim = simulate("candidate_constant_load.toml");
    const double i_expected = P * v / (v * v + 1.0);
    for (std::size_t row = 0; row < sim.rows(); ++row) {
      EXPECT_NEAR(sim.column("load.i")[row], i_expected, 1e-12 * i_expected);
      EXPECT_NEAR(sim.column("load.P_elec")[row], v * i_expected, 1e-9);
      EXPECT_NEAR(sim.column("dc.p.i")[row], -i_expected, 1e-12 * i_expected) << "the source delivers it";
    }
  }
  {
    // A guard far below the bus voltage: the load draws P itself, and the current P/v.
    const SignalTable sim = simulate("candidate_constant_load.toml", {"load.v_guard=1e-4"});
    for (std::size_t row = 0; row < sim.rows(); ++row) {
      EXPECT_NEAR(sim.column("load.P_elec")[row], P, 1e-9);
      EXPECT_NEAR(sim.column("load.i")[row], P / v, 1e-12);
    }
  }
}

// candidate_thermostatic_load.toml: T rises 1 K/s from 290 K to 320 K (t = 30 s) and falls back
// (t = 60 s). On at 310 K rising (t = 20 s), not off at 310 K falling (t = 40 s, hysteresis), off
// at 300 K falling (t = 50 s).
TEST(ThermostaticLoad, SwitchesWithHysteresisAndDrawsPOnWhileOn) {
  const SignalTable sim = simulate("candidate_thermostatic_load.toml");
  const double P_on = 2000.0, v = 360.0, t_on = 20.0, t_off = 50.0;
  const double p_drawn = P_on * v * v / (v * v + 1.0);  // v_guard = 1 V
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double on = sim.column("load.on")[row];
    // Every sample but those at the switching instants themselves (where either value is right):
    // off before T_on, on while T rises to 320 K and falls back through the band, off below T_off.
    if (std::abs(t - t_on) > 1e-6 && std::abs(t - t_off) > 1e-6) {
      const bool expected_on = t > t_on && t < t_off;
      EXPECT_EQ(on, expected_on ? 1.0 : 0.0) << "t = " << t << ", T = " << sim.column("load.T")[row];
      EXPECT_NEAR(sim.column("load.P_elec")[row], expected_on ? p_drawn : 0.0, 1e-9) << "t = " << t;
    }
  }
  // Energy: P_on (less the guard's 1/(v^2 + 1)) times the 30 s on-time, which pins both switching
  // instants to within 1e-9 of the on-time (3e-8 s).
  EXPECT_NEAR(sim.column("load.E_elec").back(), p_drawn * (t_off - t_on), 1e-9 * P_on * (t_off - t_on));

  // Hysteresis matters: with T_off = T_on = 310 K it switches off at t = 40 s instead.
  const SignalTable narrow = simulate("candidate_thermostatic_load.toml", {"load.T_off=310"});
  EXPECT_NEAR(narrow.column("load.E_elec").back(), p_drawn * 20.0, 1e-9 * P_on * 20.0);
}

// candidate_ambient_load.toml: the ambient temperature rises 1 K/s from -10 C (t = 0) to 40 C
// (t = 50 s), where it stays to t = 60 s. The load heats at G_heat per kelvin below 18 C, cools at
// G_cool per kelvin above 24 C and draws nothing between; over the ramp each side's energy is G
// times half the square of the seconds it is active (28 s and 16 s), then 16 K of cooling for 10 s.
TEST(AmbientLoad, HeatsBelowItsDeadBandCoolsAboveItAndDrawsNothingWithin) {
  const SignalTable sim = simulate("candidate_ambient_load.toml");
  const double G_heat = 200.0, G_cool = 100.0, T_heat = 291.15, T_cool = 297.15, v = 360.0;
  const double guard = v * v / (v * v + 1.0);  // v_guard = 1 V
  int heating = 0, idle = 0, cooling = 0;
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double T = sim.column("load.T")[row];
    const double P = G_heat * std::max(0.0, T_heat - T) + G_cool * std::max(0.0, T - T_cool);
    EXPECT_NEAR(sim.column("load.P_elec")[row], P * guard, 1e-9 * G_heat) << "T = " << T;
    heating += T < T_heat - 0.1, idle += T > T_heat + 0.1 && T < T_cool - 0.1, cooling += T > T_cool + 0.1;
  }
  EXPECT_GT(heating, 10);
  EXPECT_GT(idle, 10);
  EXPECT_GT(cooling, 10);
  const double energy = (G_heat * 28.0 * 28.0 / 2 + G_cool * (16.0 * 16.0 / 2 + 16.0 * 10.0)) * guard;
  EXPECT_NEAR(sim.column("load.E_elec").back(), energy, 1e-6 * energy);
}

TEST(Grade, IntoVehicleBodyAddsTheWeightComponentAtConstantSpeed) {
  constexpr double kMass = 1757.7, kGravity = 9.80665, kWheelRadius = 0.316;  // VehicleBody defaults
  const double flat_torque = simulate("candidate_grade.toml").column("driver.tau").back();
  for (const double grade : {0.04, -0.06}) {
    const SignalTable sim = simulate("candidate_grade.toml", {"road.grade=" + std::to_string(grade)});
    const double expected = kMass * kGravity * std::sin(std::atan(grade));
    EXPECT_NEAR(sim.column("road.y").back(), grade, 1e-15);
    EXPECT_NEAR((sim.column("driver.tau").back() - flat_torque) / kWheelRadius, expected, 1e-6 * std::abs(expected))
        << "grade " << grade;
    EXPECT_NEAR(sim.column("body.F_grade").back(), expected, 1e-9 * std::abs(expected)) << "grade " << grade;
  }
}

TEST(SensorOffset, AddsTheOffsetToItsInput) {
  const SignalTable sim = simulate("candidate_sensor_offset.toml");
  ASSERT_GT(sim.rows(), 10u);
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double truth = 3.0 * std::sin(2 * M_PI * 0.5 * t);
    EXPECT_NEAR(sim.column("sensor.u")[row], truth, 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("sensor.y")[row], truth - 1.25, 1e-12) << "t = " << t;
  }
}

// BatteryPack's r_scale and r_Ea_extra (resistance_temperature, a resistance error): R0, R1 and R2
// are the tables' values times r_scale*exp(r_Ea_extra/R_gas*(1/T - 1/r_T_ref)); the defaults (1, 0)
// leave them as they are. The pack is held at 10 C by a huge heat capacity.
TEST(BatteryPackResistanceFactor, ScalesTheResistancesByTheArrheniusFactor) {
  const double T = 283.15, T_ref = 298.15, Ea = 20000.0, scale = 1.5, R_gas = 8.314462618;
  const std::string cold = "pack.T_start=" + std::to_string(T);
  const SignalTable base = simulate("battery_constant_current.toml", {cold});
  const SignalTable changed = simulate("battery_constant_current.toml",
                                       {cold, "pack.r_scale=" + std::to_string(scale), "pack.r_Ea_extra=" + std::to_string(Ea)});
  const double factor = scale * std::exp(Ea / R_gas * (1 / T - 1 / T_ref));
  EXPECT_GT(factor, 2.0) << "sanity: 20 kJ/mol more than doubles the resistance 15 K below r_T_ref";
  ASSERT_EQ(base.rows(), changed.rows());
  for (const char* name : {"pack.R0", "pack.R1", "pack.R2"}) {
    // The SOC follows the same charge count (a constant current), so the tables read the same rows.
    for (std::size_t row = 0; row < base.rows(); ++row) {
      ASSERT_NEAR(changed.column("pack.T")[row], T, 1e-6);
      EXPECT_NEAR(changed.column(name)[row], factor * base.column(name)[row], 1e-9 * factor * base.column(name)[row])
          << name << " at t = " << base.time()[row];
    }
  }
}

}  // namespace
