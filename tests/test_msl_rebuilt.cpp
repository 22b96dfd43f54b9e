// The MSL examples of ../shared/reference/msl/MORE_EXAMPLES.md whose reference trajectories are
// withheld: OneWayClutch, OneWayClutchDisengaged, SimpleGearShift and CCCV_CellRC. Each is checked against
// physics worked out by hand (free-flight and locked-phase solutions, ratios, per-mode torques)
// and the energy balance, never against lever's own earlier output.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

constexpr double kPi = 3.14159265358979323846;

const test::SignalTable& simulated(const std::string& example) {
  static std::map<std::string, test::SignalTable> cache;
  auto it = cache.find(example);
  if (it == cache.end()) {
    auto model = load_model(test::source_path("models/msl/" + example + ".toml"));
    const Results results = simulate(*model->dae, model->system, model->layout, options_from(model->netlist.settings),
                                     model->observable_variables(), nullptr);
    it = cache.emplace(example, test::to_signal_table(results)).first;
  }
  return it->second;
}

// Trapezoidal integral of f(row) over the output grid. A time event on an output instant (a
// pulse edge) fires just after it (relations switch 1e-10 past their edge), so the row there
// still holds the value before: an interval where `switched` says the regime changed between
// its ends is all after the switch and takes its right value.
double integral(const test::SignalTable& s, const std::function<double(std::size_t)>& f,
                const std::function<bool(std::size_t)>& switched = {}) {
  const auto& t = s.time();
  double sum = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double left = switched && switched(k) ? f(k) : f(k - 1);
    sum += 0.5 * (f(k) + left) * (t[k] - t[k - 1]);
  }
  return sum;
}

// First output time at which flag(row) holds.
double first_time(const test::SignalTable& s, const std::function<bool(std::size_t)>& flag) {
  for (std::size_t k = 0; k < s.rows(); ++k)
    if (flag(k)) return s.time()[k];
  return NAN;
}

// One RK4 step of dw/dt = f(w).
double rk4(const std::function<double(double)>& f, double w, double h) {
  const double k1 = f(w), k2 = f(w + 0.5 * h * k1), k3 = f(w + 0.5 * h * k2), k4 = f(w + h * k3);
  return w + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

void expect_signals(const std::string& example, const std::vector<std::string>& names) {
  const test::SignalTable& s = simulated(example);
  for (const std::string& name : names) EXPECT_TRUE(s.has(name)) << example << " has no output " << name;
}

// ---------------------------------------------------------------------------------- OneWayClutch

TEST(MslOneWayClutch, WritesTheDocumentedSignals) {
  expect_signals("OneWayClutch", {"inertiaIn.phi", "inertiaIn.w", "oneWayClutch.phi_rel", "oneWayClutch.w_rel"});
  expect_signals("OneWayClutchDisengaged",
                 {"inertiaIn.phi", "inertiaIn.w", "oneWayClutch.phi_rel", "oneWayClutch.w_rel"});
}

TEST(MslOneWayClutch, NeverTurnsInTheLockingDirection) {
  for (const char* example : {"OneWayClutch", "OneWayClutchDisengaged"}) {
    const test::SignalTable& s = simulated(example);
    for (double w_rel : s.column("oneWayClutch.w_rel")) ASSERT_GE(w_rel, -1e-8) << example;
  }
}

// Until the first lock, inertiaIn flies free under 10*sin(6*pi*t) from w = -0.5; it locks when
// its speed reaches inertiaOut's (0), at cos(6*pi*t) = 1 - 0.5*6*pi/10. Locked, the pair (J = 2)
// takes half the torque until the torque reverses at t = 1/6 s, when the freewheel releases
// (disengaged: the breakaway torque is 1e-4 of the sliding one) and inertiaOut coasts on.
TEST(MslOneWayClutch, FreeFlightLockAndReleaseMatchTheHandSolution) {
  const test::SignalTable& s = simulated("OneWayClutch");
  const double a = 10 / (6 * kPi);
  const double t_lock = std::acos(1 - 0.5 / a) / (6 * kPi);
  const double dt = s.time()[1] - s.time()[0];
  const auto& w_in = s.column("inertiaIn.w");
  const auto& w_out = s.column("inertiaOut.w");
  const auto& stuck = s.column("oneWayClutch.stuck");
  for (std::size_t k = 0; s.time()[k] < t_lock - dt; ++k) {
    EXPECT_NEAR(w_in[k], -0.5 + a * (1 - std::cos(6 * kPi * s.time()[k])), 1e-5) << "t = " << s.time()[k];
  }
  EXPECT_NEAR(first_time(s, [&](std::size_t k) { return stuck[k] != 0; }), t_lock, dt);
  const double w_release = 0.5 * a * (std::cos(6 * kPi * t_lock) + 1);
  for (std::size_t k = 0; k < s.rows(); ++k) {
    if (s.time()[k] > 1.0 / 6 + dt && s.time()[k] < 0.3) {
      EXPECT_NEAR(w_out[k], w_release, 1e-5) << s.time()[k];
    }
  }
}

// Engaged (f = 1 from 0.3 s for 0.65 s of every 1.3 s) and sliding, the clutch carries
// mu*cgeo*fn = 0.5*1*3 N*m; disengaged and sliding, nothing; stuck, at most peak times that.
TEST(MslOneWayClutch, TorquePerModeIsTheFrictionLaw) {
  const test::SignalTable& s = simulated("OneWayClutch");
  const auto& tau = s.column("oneWayClutch.tau");
  const auto& stuck = s.column("oneWayClutch.stuck");
  const auto& f = s.column("engagement.y");
  const auto& w_rel = s.column("oneWayClutch.w_rel");
  const auto& w_in = s.column("inertiaIn.w");
  const auto& w_out = s.column("inertiaOut.w");
  int sliding_engaged = 0, locked_engaged = 0;
  for (std::size_t k = 1; k + 1 < s.rows(); ++k) {
    if (stuck[k - 1] != stuck[k + 1] || f[k - 1] != f[k + 1]) continue;  // a switch between samples
    if (stuck[k] != 0) {
      EXPECT_NEAR(w_in[k], w_out[k], 1e-8) << s.time()[k];
      EXPECT_LE(std::abs(tau[k]), 25 * 1.5 + 1e-9) << s.time()[k];
      locked_engaged += f[k] > 0;
    } else if (f[k] > 0) {
      EXPECT_GT(w_rel[k], 0) << s.time()[k];
      EXPECT_NEAR(tau[k], 1.5, 1e-9) << s.time()[k];
      ++sliding_engaged;
    } else {
      EXPECT_NEAR(tau[k], 0, 1e-9) << s.time()[k];
    }
  }
  EXPECT_GT(sliding_engaged, 100);
  EXPECT_GT(locked_engaged, 100);
}

// Work of the input torque = kinetic energy gained + heat of the sliding clutch.
void expect_energy_balance(const std::string& example, const std::string& load_torque) {
  const test::SignalTable& s = simulated(example);
  const auto& w_in = s.column("inertiaIn.w");
  const auto& w_out = s.column("inertiaOut.w");
  const auto& drive = s.column("drive.tau");
  const auto& tau = s.column("oneWayClutch.tau");
  const auto& w_rel = s.column("oneWayClutch.w_rel");
  const double work = integral(s, [&](std::size_t k) {
    return drive[k] * w_in[k] + (load_torque.empty() ? 0.0 : s.column(load_torque)[k] * w_out[k]);
  });
  const auto& f = s.column("engagement.y");
  const auto engaged_or_released = [&](std::size_t k) { return f[k] != f[k - 1]; };
  const double heat = integral(s, [&](std::size_t k) { return tau[k] * w_rel[k]; }, engaged_or_released);
  const std::size_t end = s.rows() - 1;
  const double kinetic = 0.5 * (w_in[end] * w_in[end] + w_out[end] * w_out[end]) - 0.5 * (0.25 + 0);
  const double scale = integral(s, [&](std::size_t k) { return std::abs(drive[k] * w_in[k]); });
  EXPECT_GT(heat, -1e-9) << example << ": friction must dissipate";
  EXPECT_NEAR(work, kinetic + heat, 1e-4 * scale) << example << ": work " << work << ", kinetic " << kinetic
                                                 << ", heat " << heat;
}

TEST(MslOneWayClutch, EnergyBalances) { expect_energy_balance("OneWayClutch", ""); }
TEST(MslOneWayClutch, DisengagedEnergyBalances) {
  expect_energy_balance("OneWayClutchDisengaged", "load_torque.tau");
}

// Disengaged it is a freewheel: free, inertiaOut decelerates at 0.3 rad/s^2 under its -0.3 N*m
// and the clutch carries nothing; stuck, both turn together and the torque is in the locking
// direction only.
TEST(MslOneWayClutch, DisengagedIsAFreewheel) {
  const test::SignalTable& s = simulated("OneWayClutchDisengaged");
  const auto& t = s.time();
  const auto& stuck = s.column("oneWayClutch.stuck");
  const auto& tau = s.column("oneWayClutch.tau");
  const auto& w_in = s.column("inertiaIn.w");
  const auto& w_out = s.column("inertiaOut.w");
  int free_steps = 0;
  for (std::size_t k = 1; k < s.rows(); ++k) {
    if (stuck[k] != 0 && stuck[k - 1] != 0) {
      EXPECT_NEAR(w_in[k], w_out[k], 1e-8) << t[k];
      EXPECT_LE(tau[k], 1e-4 * 1.5 + 1e-9) << t[k];
    } else if (stuck[k] == 0 && stuck[k - 1] == 0) {
      EXPECT_NEAR(tau[k], 0, 1e-9) << t[k];
      EXPECT_NEAR((w_out[k] - w_out[k - 1]) / (t[k] - t[k - 1]), -0.3, 1e-6) << t[k];
      ++free_steps;
    }
  }
  EXPECT_GT(free_steps, 500);
}

// ------------------------------------------------------------------------------- SimpleGearShift

TEST(MslSimpleGearShift, WritesTheDocumentedSignals) {
  expect_signals("SimpleGearShift", {"clutch.phi_rel", "clutch.w_rel", "engine.phi", "engine.w", "load.phi", "load.w",
                                     "brake.mode", "clutch.mode"});
}

// Ring braked: load/engine = 1/(1 + 1.5). Clutched (sun and ring locked): the set turns as one.
TEST(MslSimpleGearShift, SpeedRatioPerGear) {
  const test::SignalTable& s = simulated("SimpleGearShift");
  const auto& w_e = s.column("engine.w");
  const auto& w_l = s.column("load.w");
  const auto& brake = s.column("brake.mode");
  const auto& clutch = s.column("clutch.mode");
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double t = s.time()[k];
    if (t < 0.5) {  // at rest; parameters as tape inputs leave round-off (1e-35) where folding left 0
      EXPECT_NEAR(w_e[k], 0.0, 1e-30) << t;
      EXPECT_NEAR(w_l[k], 0.0, 1e-30) << t;
    } else if (t > 0.6 && t < 2.0) {
      EXPECT_NEAR(w_l[k] / w_e[k], 0.4, 1e-8) << t;
      EXPECT_EQ(brake[k], 0.0) << t;   // stuck
      EXPECT_EQ(clutch[k], 2.0) << t;  // free
    } else if (t > 2.15) {
      EXPECT_NEAR(w_l[k] / w_e[k], 1.0, 1e-8) << t;
      EXPECT_EQ(brake[k], 2.0) << t;
      EXPECT_EQ(clutch[k], 0.0) << t;
    }
  }
}

// Drag on the load: -20*(w/w_nom)^2 N*m, w_nom = 100 rpm. First gear reflects everything to the
// load: (J_load + 2.5^2*J_engine)*dw/dt = 2.5*20 - 20*(w/w_nom)^2, so w = sqrt(a/b)*tanh(sqrt(a*b)*(t - 0.5)).
// Direct drive: (J_load + J_engine)*dw/dt = 20 - 20*(w/w_nom)^2 from the speed after the shift.
TEST(MslSimpleGearShift, LoadSpeedFollowsTheReflectedInertiaSolution) {
  const test::SignalTable& s = simulated("SimpleGearShift");
  const double w_nom = 100 * 2 * kPi / 60;
  const double a = 50 / 16.25, b = 20 / (16.25 * w_nom * w_nom);
  const auto& w_l = s.column("load.w");
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double t = s.time()[k];
    if (t > 0.5 && t < 2.0) {
      EXPECT_NEAR(w_l[k], std::sqrt(a / b) * std::tanh(std::sqrt(a * b) * (t - 0.5)), 1e-5) << t;
    }
  }
  std::size_t from = 0;
  while (s.time()[from] < 2.2) ++from;
  double w = w_l[from];
  const auto direct = [&](double v) { return (20 - 20 * (v / w_nom) * (v / w_nom)) / 11; };
  const double h = 1e-4;
  for (std::size_t k = from + 1; k < s.rows(); ++k) {
    const int steps = static_cast<int>(std::lround((s.time()[k] - s.time()[k - 1]) / h));
    for (int i = 0; i < steps; ++i) w = rk4(direct, w, h);
    EXPECT_NEAR(w_l[k], w, 1e-5) << s.time()[k];
  }
}

// Engine work = kinetic energy + drag work + heat in the clutch and the brake while they slip.
TEST(MslSimpleGearShift, EnergyBalances) {
  const test::SignalTable& s = simulated("SimpleGearShift");
  const auto& w_e = s.column("engine.w");
  const auto& w_l = s.column("load.w");
  const auto& drive = s.column("drive.tau");
  const auto& drag = s.column("drag.tau");
  const auto& clutch_tau = s.column("clutch.tau");
  const auto& clutch_w = s.column("clutch.w_rel");
  const auto& brake_tau = s.column("brake.tau");
  const auto& brake_w = s.column("brake.w_rel");
  const double work = integral(s, [&](std::size_t k) { return drive[k] * w_e[k]; });
  const double drag_work = integral(s, [&](std::size_t k) { return drag[k] * w_l[k]; });
  const double heat = integral(s, [&](std::size_t k) { return clutch_tau[k] * clutch_w[k] + brake_tau[k] * brake_w[k]; });
  const std::size_t end = s.rows() - 1;
  const double kinetic = 0.5 * w_e[end] * w_e[end] + 0.5 * 10 * w_l[end] * w_l[end];
  EXPECT_GT(heat, 1.0);  // the shift slips for about 0.1 s under 100 N*m
  EXPECT_NEAR(work + drag_work, kinetic + heat, 1e-4 * work) << "work " << work << ", drag " << drag_work
                                                            << ", kinetic " << kinetic << ", heat " << heat;
}

// ----------------------------------------------------------------------------------- CCCV_CellRC

constexpr double kRi = 4.2 / 1200, kQnom = 18000, kCurrent = 25, kRamp = 60;

// Charger current during constant current: ramped up over the first 60 s.
double cc_current(double t) { return kCurrent * std::min(1.0, t / kRamp); }

// RC element (R, tau) driven by the ramp-then-constant current, from v = 0: the exact solution
// of tau*dv/dt + v = R*i(t).
double rc_voltage(double R, double tau, double t) {
  const double slope = R * kCurrent / kRamp;
  if (t <= kRamp) return slope * (t - tau * (1 - std::exp(-t / tau)));
  const double at_ramp_end = slope * (kRamp - tau * (1 - std::exp(-kRamp / tau)));
  return R * kCurrent + (at_ramp_end - R * kCurrent) * std::exp(-(t - kRamp) / tau);
}

// The switch to constant voltage comes when 4.2 V = OCV + 25 A * Ri (the RC elements long settled):
// f(SOC) = 1 - 25/1200, between the table's nodes (0.90, 0.964) and (0.95, 0.980); the charge
// counted by then is 25 A * (t - 30 s) from SOC 0.1.
double expected_switch_time() {
  const double f = 1 - kCurrent * kRi / 4.2;
  const double soc = 0.90 + 0.05 * (f - 0.964) / (0.980 - 0.964);
  return 30 + (soc - 0.1) * kQnom / kCurrent;
}

TEST(MslCCCVCellRC, WritesTheDocumentedSignals) {
  expect_signals("CCCV_CellRC", {"cell.cell.capacitor[1].v", "cell.cell.capacitor[2].v", "cell.cell.limIntegrator.y",
                                 "cell.limIntegrator.y", "energy.y"});
}

TEST(MslCCCVCellRC, ConstantCurrentPhaseMatchesTheCircuitSolution) {
  const test::SignalTable& s = simulated("CCCV_CellRC");
  const auto& t = s.time();
  const auto& v1 = s.column("cell.cell.capacitor[1].v");
  const auto& v2 = s.column("cell.cell.capacitor[2].v");
  const auto& soc = s.column("cell.limIntegrator.y");
  const auto& soc_ocv = s.column("cell.cell.limIntegrator.y");
  const auto& i = s.column("cell.i");
  const double t_switch = expected_switch_time();
  for (std::size_t k = 0; k < s.rows() && t[k] < t_switch - 2; ++k) {
    EXPECT_NEAR(i[k], cc_current(t[k]), 1e-6) << t[k];
    // rtol 1e-6 and atol 1e-9 (the netlist's settings) on voltages of a few mV.
    EXPECT_NEAR(v1[k], rc_voltage(0.2 * kRi, 60, t[k]), 1e-7) << t[k];
    EXPECT_NEAR(v2[k], rc_voltage(0.1 * kRi, 10, t[k]), 1e-7) << t[k];
    const double charge = t[k] <= kRamp ? kCurrent * t[k] * t[k] / (2 * kRamp) : kCurrent * (t[k] - kRamp / 2);
    EXPECT_NEAR(soc[k], 0.1 + charge / kQnom, 1e-7) << t[k];
    // The self-discharge current (about 1 mA) bypasses the OCV source: its SOC lags slightly.
    EXPECT_GE(soc[k] - soc_ocv[k], -1e-12) << t[k];
    EXPECT_LE(soc[k] - soc_ocv[k], 1e-3 * t[k] / kQnom + 1e-12) << t[k];
  }
}

TEST(MslCCCVCellRC, SwitchesOnceToConstantVoltageAtTheEndOfChargeVoltage) {
  const test::SignalTable& s = simulated("CCCV_CellRC");
  const auto& t = s.time();
  const auto& v = s.column("cell.v");
  const auto& i = s.column("cell.i");
  const auto& cv = s.column("charger.cv");
  const double t_cv = first_time(s, [&](std::size_t k) { return cv[k] != 0; });
  EXPECT_NEAR(t_cv, expected_switch_time(), 1.0);
  EXPECT_LT(t_cv, 648.0);  // the documented 0.9*3600/5 s, ignoring the resistive drop
  for (std::size_t k = 1; k < s.rows(); ++k) {
    if (t[k] < t_cv) {
      EXPECT_LT(v[k], 4.2) << t[k];
    } else {
      EXPECT_EQ(cv[k], 1.0) << t[k];  // latched
      EXPECT_NEAR(v[k], 4.2, 1e-9) << t[k];
      if (t[k - 1] >= t_cv) {
        EXPECT_LE(i[k], i[k - 1] + 1e-9) << t[k];  // the current tapers off
      }
    }
  }
  EXPECT_LT(i.back(), 0.01 * kCurrent);
  EXPECT_LT(s.column("cell.limIntegrator.y").back(), 1.0);
}

// Energy delivered = energy stored behind the OCV + resistive heat + energy left in the capacitors.
TEST(MslCCCVCellRC, EnergyBalances) {
  const test::SignalTable& s = simulated("CCCV_CellRC");
  const auto col = [&](const std::string& name) -> const std::vector<double>& { return s.column(name); };
  const auto& v = col("cell.v");
  const auto& i = col("cell.i");
  const double delivered = integral(s, [&](std::size_t k) { return v[k] * i[k]; });
  EXPECT_NEAR(col("energy.y").back(), delivered, 1e-5 * delivered);
  const double stored = integral(s, [&](std::size_t k) { return col("cell.cell.ocv.v")[k] * col("cell.cell.ocv.i")[k]; });
  double heat = 0;
  for (const char* r : {"cell.cell.r0", "cell.cell.resistor[1]", "cell.cell.resistor[2]", "cell.cell.selfDischarge"}) {
    const std::string name = r;
    heat += integral(s, [&](std::size_t k) { return col(name + ".v")[k] * col(name + ".i")[k]; });
  }
  const double v1 = col("cell.cell.capacitor[1].v").back(), v2 = col("cell.cell.capacitor[2].v").back();
  const double capacitors = 0.5 * (60 / (0.2 * kRi)) * v1 * v1 + 0.5 * (10 / (0.1 * kRi)) * v2 * v2;
  EXPECT_GT(heat, 0);
  EXPECT_NEAR(delivered, stored + heat + capacitors, 1e-5 * delivered)
      << "stored " << stored << ", heat " << heat << ", capacitors " << capacitors;
}

}  // namespace
}  // namespace lever
