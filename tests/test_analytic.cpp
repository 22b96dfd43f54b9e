// Small netlists (tests/models/) simulated through the library and compared with closed-form
// solutions derived by hand in the comments here, or with conservation laws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

using lever::test::SignalTable;
constexpr double kPi = std::numbers::pi;

SignalTable simulate(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return lever::test::to_signal_table(lever::test::simulate_netlist(lever::test::test_model(file), overrides));
}

double at(const SignalTable& table, const std::string& name, double t) {
  return lever::test::interpolate(table.time(), table.column(name), t);
}

// Times where a signal changes sign, located by linear interpolation between samples.
std::vector<double> zero_crossings(const SignalTable& table, const std::string& name) {
  const std::vector<double>& t = table.time();
  const std::vector<double>& y = table.column(name);
  std::vector<double> crossings;
  for (std::size_t k = 1; k < y.size(); ++k)
    if ((y[k - 1] < 0) != (y[k] < 0)) crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]));
  return crossings;
}

// ---- RC discharge (rc_discharge.toml): C*dv/dt = -v/R, so v = V0*exp(-t/(R*C)) ----

TEST(AnalyticRc, CapacitorDischargesExponentially) {
  const double V0 = 10.0, R = 1000.0, C = 1e-3;
  const SignalTable sim = simulate("rc_discharge.toml");
  for (double t : {0.0, 0.1, 0.5, 1.0, 2.0, 3.0}) {
    const double v = V0 * std::exp(-t / (R * C));
    EXPECT_NEAR(at(sim, "capacitor.v", t), v, 1e-4 * v) << "t = " << t;
    // The capacitor's current leaves through the resistor: both measured from p (the top node) to n.
    EXPECT_NEAR(at(sim, "resistor.i", t), v / R, 1e-4 * v / R) << "t = " << t;
    EXPECT_NEAR(at(sim, "capacitor.i", t), -v / R, 1e-4 * v / R) << "t = " << t;
  }
}

// ---- LC oscillation (lc_oscillator.toml): v = V0*cos(t/sqrt(L*C)), i = V0*sqrt(C/L)*sin(t/sqrt(L*C)) ----

constexpr double kLcV0 = 2.0, kLcL = 1.0, kLcC = 1.0 / (4 * kPi * kPi);

TEST(AnalyticLc, PeriodFromZeroCrossingsIsTwoPiSqrtLC) {
  const double period = 2 * kPi * std::sqrt(kLcL * kLcC);  // 1 s
  const SignalTable sim = simulate("lc_oscillator.toml");
  const std::vector<double> crossings = zero_crossings(sim, "capacitor.v");
  ASSERT_GE(crossings.size(), 9u) << "5 s of a 1 s oscillation";
  EXPECT_NEAR(crossings.front(), period / 4, 1e-4 * period) << "v = V0*cos(w*t) first crosses zero at T/4";
  for (std::size_t k = 0; k + 2 < crossings.size(); ++k)
    EXPECT_NEAR(crossings[k + 2] - crossings[k], period, 1e-4 * period)
        << "between crossings " << k << " and " << k + 2;
}

TEST(AnalyticLc, EnergyIsConserved) {
  const double energy = kLcC * kLcV0 * kLcV0 / 2;
  const SignalTable sim = simulate("lc_oscillator.toml");
  const std::vector<double>& v = sim.column("capacitor.v");
  const std::vector<double>& i = sim.column("inductor.i");
  double peak_current = 0;
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    EXPECT_NEAR(kLcC * v[row] * v[row] / 2 + kLcL * i[row] * i[row] / 2, energy, 1e-4 * energy)
        << "t = " << sim.time()[row];
    peak_current = std::max(peak_current, std::abs(i[row]));
  }
  // All of it passes through the inductor once per half period: L*i_max^2/2 = C*V0^2/2.
  EXPECT_NEAR(peak_current, kLcV0 * std::sqrt(kLcC / kLcL), 1e-4 * peak_current);
}

// ---- Gear train (gear_train.toml) ----
// IdealGear: a.w = r*b.w and b.tau = -r*a.tau, so a.tau*a.w + b.tau*b.w = 0: the gears pass power
// on without loss, and the input power tau*w1 only changes the kinetic energy
//   KE = (J1*w1^2 + J2*w2^2 + J3*w3^2)/2,  w2 = w1/r1,  w3 = w2/r2,
//      = J_eff*w1^2/2                     with J_eff = J1 + J2/r1^2 + J3/(r1*r2)^2.
// tau*w1 = d(KE)/dt = J_eff*w1*dw1/dt gives dw1/dt = tau/J_eff: from rest, w1 = tau*t/J_eff,
// and the work done, tau*phi1 (phi1 = integral of w1, from 0), equals KE at every time.

TEST(AnalyticGearTrain, SpeedsFollowTheRatiosAndPowerBalances) {
  const double tau = 3.0, J1 = 0.5, J2 = 2.0, J3 = 5.0, r1 = 4.0, r2 = 2.5;
  const double J_eff = J1 + J2 / (r1 * r1) + J3 / (r1 * r2 * r1 * r2);
  const SignalTable sim = simulate("gear_train.toml");
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double w1 = sim.column("inertia1.w")[row];
    const double w2 = sim.column("inertia2.w")[row];
    const double w3 = sim.column("inertia3.w")[row];
    EXPECT_NEAR(w1, r1 * w2, 1e-9 * std::abs(w1) + 1e-14) << "t = " << t;
    EXPECT_NEAR(w2, r2 * w3, 1e-9 * std::abs(w2) + 1e-14) << "t = " << t;
    EXPECT_NEAR(w1, tau * t / J_eff, 1e-7 * tau * t / J_eff + 1e-12) << "t = " << t;
    const double kinetic = (J1 * w1 * w1 + J2 * w2 * w2 + J3 * w3 * w3) / 2;
    const double work = tau * sim.column("inertia1.phi")[row];
    EXPECT_NEAR(work, kinetic, 1e-7 * kinetic + 1e-12) << "t = " << t;
  }
}

// ---- Speed source through a spring (speed_source_spring.toml) ----
// w1 = W*sin(Wf*t) is imposed. With x = spring.phi_rel (x' = w2 - w1) and J2*w2' = -c*x:
//   x'' + w0^2*x = -w1' = -W*Wf*cos(Wf*t),  w0^2 = c/J2,  x(0) = 0, x'(0) = w2(0) - w1(0) = 0,
//   x = A*(cos(Wf*t) - cos(w0*t)) with A = -W*Wf/(w0^2 - Wf^2),  w2 = w1 + x'.
// inertia1 needs J1*w1' = a.tau + b.tau with b.tau = c*x (the spring pulls back), so the source
// supplies a.tau = J1*W*Wf*cos(Wf*t) - c*x: only known once w1 is differentiated through the signal.

TEST(AnalyticSpeedSource, SpringDrivenInertiaAndSourceTorque) {
  const double W = 2.0, Wf = 2 * kPi, J1 = 0.5, J2 = 1.0, c = 100.0;
  const double w0 = std::sqrt(c / J2);
  const double A = -W * Wf / (w0 * w0 - Wf * Wf);
  const SignalTable sim = simulate("speed_source_spring.toml");
  for (double t : {0.0, 0.13, 0.5, 0.77, 1.0, 1.41, 2.0}) {
    const double w1 = W * std::sin(Wf * t);
    const double x = A * (std::cos(Wf * t) - std::cos(w0 * t));
    const double w2 = w1 + A * (-Wf * std::sin(Wf * t) + w0 * std::sin(w0 * t));
    const double drive = J1 * W * Wf * std::cos(Wf * t) - c * x;
    EXPECT_NEAR(at(sim, "inertia1.w", t), w1, 1e-9 * W) << "t = " << t;
    EXPECT_NEAR(at(sim, "spring.phi_rel", t), x, 1e-5 * std::abs(A)) << "t = " << t;
    EXPECT_NEAR(at(sim, "inertia2.w", t), w2, 1e-5 * W) << "t = " << t;
    EXPECT_NEAR(at(sim, "inertia1.a.tau", t), drive, 1e-5 * c * std::abs(A)) << "t = " << t;
    EXPECT_NEAR(at(sim, "speed.flange.tau", t), -drive, 1e-5 * c * std::abs(A)) << "t = " << t;
  }
}

// ---- Composite type (rc_sections.toml with RCSection from rc_section_library.toml) ----
// Flat equivalent: R1, C1, R2, C2 in one series loop. With i the loop current into section1.p,
// C_k*dv_k/dt = i and (R1 + R2)*i + v1 + v2 = 0. The sum s = v1 + v2 decays with
// tau = (R1 + R2)*Cs, Cs = C1*C2/(C1 + C2): s = s0*exp(-t/tau), i = -s/(R1 + R2), and
// v_k = v_k(0) - (Cs/C_k)*s0*(1 - exp(-t/tau)). The type computes C = tau_k/R_k from its parameters.

TEST(AnalyticComposite, TwoSectionsMatchTheFlatSeriesLoop) {
  const double R1 = 1000.0, C1 = 1.0 / R1, v10 = 5.0;
  const double R2 = 2000.0, C2 = 3.0 / R2, v20 = -1.0;
  const double Cs = C1 * C2 / (C1 + C2), tau = (R1 + R2) * Cs, s0 = v10 + v20;
  const SignalTable sim = simulate("rc_sections.toml");
  for (double t : {0.0, 0.2, 1.0, 1.8, 3.0, 6.0}) {
    const double decay = std::exp(-t / tau);
    const double v1 = v10 - Cs / C1 * s0 * (1 - decay);
    const double v2 = v20 - Cs / C2 * s0 * (1 - decay);
    const double i = -s0 * decay / (R1 + R2);
    EXPECT_NEAR(at(sim, "section1.capacitor.v", t), v1, 1e-5 * std::abs(v10)) << "t = " << t;
    EXPECT_NEAR(at(sim, "section2.capacitor.v", t), v2, 1e-5 * std::abs(v10)) << "t = " << t;
    const double i_tolerance = 1e-5 * std::abs(s0) / (R1 + R2);
    EXPECT_NEAR(at(sim, "section1.p.i", t), i, i_tolerance) << "t = " << t;
    EXPECT_NEAR(at(sim, "section1.resistor.i", t), i, i_tolerance) << "t = " << t;
    EXPECT_NEAR(at(sim, "section2.capacitor.i", t), i, i_tolerance) << "t = " << t;
    EXPECT_NEAR(at(sim, "section2.n.i", t), -i, i_tolerance) << "t = " << t;
  }
}

// ---- Units (units.toml): "100 uF", "4.7 mOhm", "0.1 kg*m^2" against the same values in SI ----

void expect_units_closed_form(const SignalTable& sim, const std::string& what) {
  const double R = 4.7e-3, C = 100e-6, J = 0.1, tau = 2.0;
  for (double t : {0.0, 2e-7, 4.7e-7, 1e-6, 1.5e-6}) {
    const double v = std::exp(-t / (R * C));
    EXPECT_NEAR(at(sim, "capacitor.v", t), v, 1e-5 * v) << what << ", t = " << t;
    EXPECT_NEAR(at(sim, "inertia.w", t), tau * t / J, 1e-9 * tau * t / J + 1e-18) << what << ", t = " << t;
  }
}

TEST(AnalyticUnits, PrefixedUnitsGiveTheSameResultAsSiNumbers) {
  const SignalTable with_units = simulate("units.toml");
  const SignalTable si = simulate("units.toml", {"capacitor.C=1e-4", "resistor.R=0.0047", "inertia.J=0.1"});
  expect_units_closed_form(with_units, "written with units");
  expect_units_closed_form(si, "SI numbers");
  ASSERT_EQ(with_units.names, si.names);
  ASSERT_EQ(with_units.rows(), si.rows());
  for (std::size_t k = 0; k < si.names.size(); ++k) {
    const std::vector<double>& a = with_units.columns[k];
    const std::vector<double>& b = si.columns[k];
    const auto [lowest, highest] = std::minmax_element(b.begin(), b.end());
    for (std::size_t row = 0; row < si.rows(); ++row)
      ASSERT_NEAR(a[row], b[row], 1e-9 * (*highest - *lowest) + 1e-300) << si.names[k] << " at row " << row;
  }
}

// ---- Table1D from CSV (table_drive.toml): u = time, integrated from 0 ----

TEST(AnalyticTable, LinearTableIntegratesPiecewise) {
  // table_points.csv: (0,0) (1,2) (2,2) (3,-1), held at -1 past u = 3. Integral by hand:
  // u^2 on [0,1]; 1 + 2(t-1) on [1,2]; 3 + 2(t-2) - 1.5(t-2)^2 on [2,3]; 3.5 - (t-3) after.
  const SignalTable sim = simulate("table_drive.toml");
  const std::vector<std::pair<double, double>> integral = {{0.5, 0.25},  {1.0, 1.0}, {1.5, 2.0}, {2.0, 3.0},
                                                           {2.5, 3.625}, {3.0, 3.5}, {4.0, 2.5}};
  for (const auto& [t, expected] : integral)
    EXPECT_NEAR(at(sim, "linear_integral.y", t), expected, 1e-6) << "t = " << t;
  const std::vector<std::pair<double, double>> values = {{0.5, 1.0}, {1.25, 2.0}, {2.5, 0.5}, {3.5, -1.0}};
  for (const auto& [t, expected] : values) EXPECT_NEAR(at(sim, "linear_table.y", t), expected, 1e-12) << "t = " << t;
}

TEST(AnalyticTable, SmoothTableReproducesAStraightLine) {
  // table_line.csv holds y = 1 + 2u on an uneven grid up to u = 3 (then held at 7): integral t + t^2,
  // then 12 + 7(t - 3).
  const SignalTable sim = simulate("table_drive.toml");
  for (double t : {0.0, 0.25, 0.8, 1.0, 2.2, 2.75, 3.0}) {
    EXPECT_NEAR(at(sim, "smooth_line.y", t), 1 + 2 * t, 1e-12) << "t = " << t;
    EXPECT_NEAR(at(sim, "smooth_line_integral.y", t), t + t * t, 1e-6) << "t = " << t;
  }
  EXPECT_NEAR(at(sim, "smooth_line.y", 3.5), 7.0, 1e-12);
  EXPECT_NEAR(at(sim, "smooth_line_integral.y", 4.0), 19.0, 1e-6);
}

TEST(AnalyticTable, SmoothTablePassesThroughThePointsWithAContinuousSlope) {
  const SignalTable sim = simulate("table_drive.toml");
  for (const auto& [u, y] : std::vector<std::pair<double, double>>{{0, 0}, {1, 2}, {2, 2}, {3, -1}})
    EXPECT_NEAR(at(sim, "smooth_table.y", u), y, 1e-12) << "u = " << u;
  // One-sided difference quotients at the inner points: equal up to O(h) for a continuous slope,
  // while the linear table's slope jumps there (by -2 at u = 1 and by -3 at u = 2).
  const double h = 0.01;
  const auto slope_jump = [&](const std::string& name, double u) {
    const double left = (at(sim, name, u) - at(sim, name, u - h)) / h;
    const double right = (at(sim, name, u + h) - at(sim, name, u)) / h;
    return right - left;
  };
  for (double u : {1.0, 2.0}) {
    EXPECT_NEAR(slope_jump("smooth_table.y", u), 0.0, 0.1) << "u = " << u;
    EXPECT_NEAR(slope_jump("linear_table.y", u), u == 1.0 ? -2.0 : -3.0, 1e-9) << "u = " << u;
  }
}

}  // namespace
