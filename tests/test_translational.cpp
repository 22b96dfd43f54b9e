// components/translational.toml and IdealRollingWheel in small netlists
// (tests/models/translational_*.toml), against closed forms derived here by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

using lever::test::SignalTable;

SignalTable simulate(const std::string& file) {
  return lever::test::to_signal_table(lever::test::simulate_netlist(lever::test::test_model(file)));
}

// ---- Rolling wheel (translational_rolling_wheel.toml) ----
// A torque T spins a wheel inertia J; the wheel (radius r) rolls a mass m against a damper d to the
// ground. With v = r*w and f = wheel.flangeT.f (into the wheel; the mass gets -f):
//   J*w' = T - wheel.flangeR.tau = T + r*f,   m*v' = -f - d*v.
// Eliminating f: (m + J/r^2)*v' = T/r - d*v, first order, so from rest
//   v = V*(1 - exp(-t/tau)),  V = T/(r*d),  tau = (m + J/r^2)/d,
//   s = V*(t - tau*(1 - exp(-t/tau))),  f = -(m*v' + d*v) with v' = (V/tau)*exp(-t/tau).

TEST(TranslationalRollingWheel, WheelDrivesTheMassToItsTerminalSpeed) {
  const double T = 3.0, J = 0.05, r = 0.25, m = 1.2, d = 2.0;
  const double V = T / (r * d), tau = (m + J / (r * r)) / d;
  const SignalTable sim = simulate("translational_rolling_wheel.toml");
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double decay = std::exp(-t / tau);
    const double v = V * (1 - decay), s = V * (t - tau * (1 - decay));
    const double f = -(m * V / tau * decay + d * v);
    EXPECT_NEAR(sim.column("body.v")[row], v, 1e-6 * V) << "t = " << t;
    EXPECT_NEAR(sim.column("body.s")[row], s, 1e-6 * V * sim.time().back()) << "t = " << t;
    EXPECT_NEAR(sim.column("wheel_inertia.w")[row], v / r, 1e-6 * V / r) << "positive spin drives forward, t = " << t;
    EXPECT_NEAR(sim.column("wheel.flangeT.f")[row], f, 1e-6 * T / r) << "t = " << t;
    EXPECT_NEAR(sim.column("wheel.flangeR.tau")[row], -r * f, 1e-6 * T) << "t = " << t;
    // The wheel passes power on without loss: tau*w + f*v = 0.
    const double rotational_power = sim.column("wheel.flangeR.tau")[row] * sim.column("wheel.flangeR.w")[row];
    const double translational_power = sim.column("wheel.flangeT.f")[row] * sim.column("wheel.flangeT.v")[row];
    EXPECT_NEAR(rotational_power + translational_power, 0.0, 1e-9 * std::abs(rotational_power) + 1e-300)
        << "t = " << t;
  }
}

// ---- Mass, spring and damper (translational_mass_spring_damper.toml) ----
// x = spring.s_rel (s_rel0 = 0), the mass's distance from the anchor: m*x'' + d*x' + c*x = F0 with
// x(0) = x0, x'(0) = 0. Underdamped (d^2 < 4*m*c), with x_eq = F0/c, sigma = d/(2*m),
// w0^2 = c/m, wd = sqrt(w0^2 - sigma^2):
//   x = x_eq + (x0 - x_eq)*exp(-sigma*t)*(cos(wd*t) + sigma/wd*sin(wd*t)),
//   v = x' = -(x0 - x_eq)*(w0^2/wd)*exp(-sigma*t)*sin(wd*t).
// The mass position starts at 0: body.s = x - x0. At the anchor the spring and damper take
// -(c*x) and -(d*v) through their a flanges, so the sensor between them and the ground reads
// f = load_cell.a.f = -(c*x + d*v).

TEST(TranslationalMassSpringDamper, DampedOscillationAboutTheLoadedRestPosition) {
  const double m = 0.5, c = 20.0, d = 0.8, F0 = 4.0, x0 = 0.5;
  const double x_eq = F0 / c, sigma = d / (2 * m), w0_squared = c / m;
  const double wd = std::sqrt(w0_squared - sigma * sigma);
  const double amplitude = std::abs(x0 - x_eq);
  const SignalTable sim = simulate("translational_mass_spring_damper.toml");
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double envelope = (x0 - x_eq) * std::exp(-sigma * t);
    const double x = x_eq + envelope * (std::cos(wd * t) + sigma / wd * std::sin(wd * t));
    const double v = -envelope * w0_squared / wd * std::sin(wd * t);
    const double v_scale = amplitude * w0_squared / wd;
    EXPECT_NEAR(sim.column("spring.s_rel")[row], x, 1e-6 * amplitude) << "t = " << t;
    EXPECT_NEAR(sim.column("body.s")[row], x - x0, 1e-6 * amplitude) << "t = " << t;
    EXPECT_NEAR(sim.column("body.v")[row], v, 1e-6 * v_scale) << "t = " << t;
    EXPECT_NEAR(sim.column("speedometer.v")[row], v, 1e-6 * v_scale) << "t = " << t;
    EXPECT_NEAR(sim.column("spring.f")[row], c * x, 1e-6 * c * amplitude) << "t = " << t;
    EXPECT_NEAR(sim.column("damper.f")[row], d * v, 1e-6 * d * v_scale) << "t = " << t;
    EXPECT_NEAR(sim.column("load_cell.f")[row], -(c * x + d * v), 1e-6 * (c * amplitude + d * v_scale)) << "t = " << t;
    EXPECT_NEAR(sim.column("push.flange.f")[row], -F0, 1e-12) << "the source pushes the mass forward, t = " << t;
  }
}

}  // namespace
