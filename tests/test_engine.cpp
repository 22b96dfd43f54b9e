// The Engine (components/engine.toml) against the public figures of the Volt Gen II's 1.5 L
// (140 N*m at 4300 rpm, 75 kW at 5600 rpm), Heywood's friction correlation worked by hand, and the
// Willans line's energy balance; fuel cut and engine off draw no fuel.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever::test {
namespace {

constexpr double kRpm = 2.0 * M_PI / 60.0;

SignalTable held(double rpm, double tau_cmd, double on = 1.0) {
  char w[64], tau[64], enable[64];
  std::snprintf(w, sizeof w, "w_set.k=%.17g", rpm * kRpm);
  std::snprintf(tau, sizeof tau, "tau_set.k=%.17g", tau_cmd);
  std::snprintf(enable, sizeof enable, "on.k=%.17g", on);
  return to_signal_table(simulate_netlist(test_model("engine_speed_held.toml"), {w, tau, enable}));
}

}  // namespace

TEST(Engine, FullLoadPassesThePublicTorqueAndPowerPoints) {
  EXPECT_NEAR(held(4300, 1000).column("engine.tau").back(), 140.0, 1e-6);
  const SignalTable at_power = held(5600, 1000);
  EXPECT_NEAR(at_power.column("engine.P_brake").back(), 75e3, 0.001 * 75e3);
}

TEST(Engine, FrictionFollowsTheHeywoodCorrelation) {
  // 2000 rpm: FMEP = 97 + 15*2 + 5*4 = 147 kPa; torque = FMEP*V_d/(4*pi) with V_d = 1.49 L
  const SignalTable s = held(2000, 80);
  EXPECT_NEAR(s.column("engine.tau_fric").back(), 147e3 * 1.49e-3 / (4 * M_PI), 1e-6);
}

TEST(Engine, FuelEnergyTimesIndicatedEfficiencyIsBrakePlusFrictionWork) {
  const SignalTable s = held(2000, 80);
  const double t = s.time().back();
  const double w = 2000 * kRpm;
  const double indicated = (s.column("engine.tau").back() + s.column("engine.tau_fric").back()) * w;
  EXPECT_NEAR(s.column("engine.E_fuel").back() * 0.44, indicated * t, 1e-6 * indicated * t);
  EXPECT_NEAR(s.column("engine.m_fuel").back(), s.column("engine.E_fuel").back() / 43e6, 1e-12);
  // best brake efficiency about 36 % at this point: below the indicated 44 %, above 30 %
  const double bte = s.column("engine.P_brake").back() / s.column("engine.P_fuel").back();
  EXPECT_GT(bte, 0.30);
  EXPECT_LT(bte, 0.44);
}

TEST(Engine, FuelCutAndEngineOffDragWithFrictionAndBurnNothing) {
  for (const SignalTable& s : {held(3000, -50), held(3000, 100, 0.0)}) {
    EXPECT_NEAR(s.column("engine.tau").back(), -s.column("engine.tau_fric").back(), 1e-9);
    EXPECT_EQ(s.column("engine.P_fuel").back(), 0.0);
    EXPECT_EQ(s.column("engine.m_fuel").back(), 0.0);
  }
}

TEST(Engine, IdleGovernorRunsTheUnloadedEngineUpToIdleOnFrictionFuel) {
  const SignalTable s = to_signal_table(simulate_netlist(test_model("engine_idle.toml")));
  const double w_idle = 1000 * kRpm;
  EXPECT_NEAR(s.column("engine.w").back(), w_idle, 1e-6 * w_idle);
  EXPECT_NEAR(s.column("engine.tau").back(), 0.0, 1e-6);
  // FMEP at 1000 rpm: 97 + 15 + 5 = 117 kPa; idle fuel = friction power / eta_i
  const double tau_fric = 117e3 * 1.49e-3 / (4 * M_PI);
  EXPECT_NEAR(s.column("engine.P_fuel").back(), tau_fric * w_idle / 0.44, 1e-6 * tau_fric * w_idle / 0.44);
}

}  // namespace lever::test
