// IdealPlanetary, PlanetaryWithInertias and QuadraticSpeedTorque (components/rotational.toml) in
// small netlists (tests/models/planetary_*.toml), against closed forms derived here by hand and
// against the gear's own invariants: Willis, the torque split and the power balance.
//
// Notation: k = ratio (ring teeth / sun teeth), T the torque on the sun, J_s, J_c, J_r the sun,
// carrier and ring inertias, F = sun.tau. The gear imposes
//   w_s + k*w_r = (1 + k)*w_c,   sun.tau = F, ring.tau = k*F, carrier.tau = -(1 + k)*F,
// and each flange's inertia sees the gear's flange torque with the opposite sign:
//   J_s*a_s = T - F,   J_c*a_c = (1 + k)*F,   J_r*a_r = -k*F.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

using lever::test::SignalTable;

constexpr double kRatio = 2.5, kSunTorque = 2.0, kJSun = 0.1;  // shared by the planetary_*.toml files

SignalTable simulate(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return lever::test::to_signal_table(lever::test::simulate_netlist(lever::test::test_model(file), overrides));
}

// Willis, the 1 : k : -(1 + k) torque split with F = sun.tau, and sum(tau*w) = 0, at every row,
// for the IdealPlanetary instance `gear` (a path such as "planetary" or "planetary.gear").
void expect_ideal_planetary_invariants(const SignalTable& sim, const std::string& gear, double k) {
  const auto& w_s = sim.column(gear + ".sun.w");
  const auto& w_c = sim.column(gear + ".carrier.w");
  const auto& w_r = sim.column(gear + ".ring.w");
  const auto& tau_s = sim.column(gear + ".sun.tau");
  const auto& tau_c = sim.column(gear + ".carrier.tau");
  const auto& tau_r = sim.column(gear + ".ring.tau");
  const auto& F = sim.column(gear + ".F");
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double speed_scale = std::abs(w_s[row]) + k * std::abs(w_r[row]) + (1 + k) * std::abs(w_c[row]);
    EXPECT_NEAR(w_s[row] + k * w_r[row], (1 + k) * w_c[row], 1e-9 * speed_scale + 1e-300) << "Willis, t = " << t;
    EXPECT_NEAR(tau_s[row], F[row], 1e-9 * std::abs(F[row]) + 1e-300) << "t = " << t;
    EXPECT_NEAR(tau_r[row], k * tau_s[row], 1e-9 * std::abs(k * tau_s[row]) + 1e-300) << "t = " << t;
    EXPECT_NEAR(tau_c[row], -(1 + k) * tau_s[row], 1e-9 * std::abs((1 + k) * tau_s[row]) + 1e-300) << "t = " << t;
    const double powers[] = {tau_s[row] * w_s[row], tau_c[row] * w_c[row], tau_r[row] * w_r[row]};
    const double largest = std::max({std::abs(powers[0]), std::abs(powers[1]), std::abs(powers[2])});
    EXPECT_NEAR(powers[0] + powers[1] + powers[2], 0.0, 1e-9 * largest + 1e-300) << "power balance, t = " << t;
  }
}

// ---- Ring held (planetary_ring_fixed.toml) ----
// w_r = 0, so w_s = (1 + k)*w_c. With a_s = (1 + k)*a_c, the sun and carrier equations give
//   J_s*(1 + k)*a_c = T - F,  F = J_c*a_c/(1 + k)
//   => J_eff*a_c = (1 + k)*T,  J_eff = J_c + (1 + k)^2*J_s  (everything referred to the carrier),
// so from rest w_c = (1 + k)*T*t/J_eff and F = J_c*T/J_eff, constant. The housing takes -k*F.

TEST(PlanetaryRingHeld, CarrierSpeedAndToothForceMatchTheClosedForm) {
  const double k = kRatio, T = kSunTorque, J_s = kJSun, J_c = 0.8;
  const double J_eff = J_c + (1 + k) * (1 + k) * J_s;
  const double F = J_c * T / J_eff;
  const SignalTable sim = simulate("planetary_ring_fixed.toml");
  expect_ideal_planetary_invariants(sim, "planetary", k);
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double w_c = (1 + k) * T * t / J_eff;
    EXPECT_NEAR(sim.column("carrier_inertia.w")[row], w_c, 1e-7 * w_c + 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("sun_inertia.w")[row], (1 + k) * w_c, 1e-7 * (1 + k) * w_c + 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.ring.w")[row], 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.F")[row], F, 1e-7 * F) << "t = " << t;
    EXPECT_NEAR(sim.column("housing.flange.tau")[row], -k * F, 1e-7 * k * F) << "t = " << t;
  }
}

// ---- Carrier held (planetary_carrier_fixed.toml): the reverse ratio ----
// w_c = 0, so w_s = -k*w_r. With a_s = -k*a_r, the sun and ring equations give
//   -k*J_s*a_r = T - F,  F = -J_r*a_r/k
//   => J_eff*a_r = -k*T,  J_eff = J_r + k^2*J_s  (referred to the ring),
// so from rest w_r = -k*T*t/J_eff (the ring turns backwards) and F = J_r*T/J_eff.

TEST(PlanetaryCarrierHeld, RingTurnsBackwardsWithTheClosedFormSpeedAndToothForce) {
  const double k = kRatio, T = kSunTorque, J_s = kJSun, J_r = 1.5;
  const double J_eff = J_r + k * k * J_s;
  const double F = J_r * T / J_eff;
  const SignalTable sim = simulate("planetary_carrier_fixed.toml");
  expect_ideal_planetary_invariants(sim, "planetary", k);
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double w_r = -k * T * t / J_eff;
    EXPECT_NEAR(sim.column("ring_inertia.w")[row], w_r, 1e-7 * std::abs(w_r) + 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("sun_inertia.w")[row], -k * w_r, 1e-7 * k * std::abs(w_r) + 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.carrier.w")[row], 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.F")[row], F, 1e-7 * F) << "t = " << t;
    EXPECT_NEAR(sim.column("housing.flange.tau")[row], (1 + k) * F, 1e-7 * (1 + k) * F) << "t = " << t;
  }
}

// ---- All three shafts free (planetary_inertias.toml, PlanetaryWithInertias) ----
// Willis differentiated, a_s + k*a_r = (1 + k)*a_c, with the three inertia equations:
//   (T - F)/J_s - k^2*F/J_r = (1 + k)^2*F/J_c
//   => F = T*J_c*J_r/(J_c*J_r + k^2*J_s*J_c + (1 + k)^2*J_s*J_r),
// constant, so every speed grows linearly from rest. Written over the common denominator it also
// holds for one zero inertia: J_c = 0 or J_r = 0 gives F = 0 (a massless shaft carries no torque).
// That flange's acceleration then follows from Willis instead. The work T*phi_s is the kinetic energy.

struct Inertias {
  double sun, carrier, ring;
};

struct Accelerations {
  double sun, carrier, ring;
};

double free_planetary_tooth_force(double k, double T, const Inertias& J) {
  return T * J.carrier * J.ring / (J.carrier * J.ring + k * k * J.sun * J.carrier + (1 + k) * (1 + k) * J.sun * J.ring);
}

// J.sun > 0 and at most one of J.carrier, J.ring zero.
Accelerations free_planetary_accelerations(double k, double T, const Inertias& J) {
  const double F = free_planetary_tooth_force(k, T, J);
  Accelerations a{(T - F) / J.sun, 0, 0};
  if (J.carrier > 0) a.carrier = (1 + k) * F / J.carrier;
  if (J.ring > 0) a.ring = -k * F / J.ring;
  if (J.carrier == 0) a.carrier = (a.sun + k * a.ring) / (1 + k);
  if (J.ring == 0) a.ring = ((1 + k) * a.carrier - a.sun) / k;
  return a;
}

void expect_free_planetary(const Inertias& J, const std::vector<std::string>& overrides) {
  const double k = kRatio, T = kSunTorque;
  const double F = free_planetary_tooth_force(k, T, J);
  const Accelerations a = free_planetary_accelerations(k, T, J);
  const SignalTable sim = simulate("planetary_inertias.toml", overrides);
  expect_ideal_planetary_invariants(sim, "planetary.gear", k);
  const double t_end = sim.time().back();
  const double speed_scale = (std::abs(a.sun) + std::abs(a.carrier) + std::abs(a.ring)) * t_end;
  // The work done by the end, an absolute scale: the angle integrated over the first steps carries
  // an error of a few atol that stays on in phi_s.
  const double energy_scale = T * a.sun * t_end * t_end / 2;
  for (std::size_t row = 0; row < sim.rows(); ++row) {
    const double t = sim.time()[row];
    const double w_s = a.sun * t, w_c = a.carrier * t, w_r = a.ring * t;
    EXPECT_NEAR(sim.column("planetary.sun.w")[row], w_s, 1e-7 * speed_scale) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.carrier.w")[row], w_c, 1e-7 * speed_scale) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.ring.w")[row], w_r, 1e-7 * speed_scale) << "t = " << t;
    EXPECT_NEAR(sim.column("planetary.gear.F")[row], F, 1e-7 * T) << "t = " << t;
    const double kinetic = (J.sun * w_s * w_s + J.carrier * w_c * w_c + J.ring * w_r * w_r) / 2;
    const double work = T * sim.column("planetary.sun_inertia.phi")[row];
    EXPECT_NEAR(work, kinetic, 1e-8 * energy_scale) << "t = " << t;
  }
}

TEST(PlanetaryWithInertias, FreeShaftsShareTheSunTorqueAsDerived) {
  expect_free_planetary({kJSun, 0.8, 1.5}, {});
}

TEST(PlanetaryWithInertias, ZeroInertiaLeavesAMasslessFlange) {
  {
    SCOPED_TRACE("J_ring = 0");
    expect_free_planetary({kJSun, 0.8, 0.0}, {"planetary.J_ring=0"});
  }
  {
    SCOPED_TRACE("J_carrier = 0");
    expect_free_planetary({kJSun, 0.0, 1.5}, {"planetary.J_carrier=0"});
  }
}

// ---- A fan on the carrier (planetary_fan.toml, QuadraticSpeedTorque) ----
// As with the ring held, J_eff*a_c = A + tau_fan with J_eff = J_c + (1 + k)^2*J_s, A = (1 + k)*T.
// The fan has tau_nominal < 0, so with B = -tau_nominal/w_nominal^2 > 0
//   TorqueDirection = false: tau_fan = -B*w*|w|   (a drag in either direction)
//   TorqueDirection = true:  tau_fan = -B*w^2     (always backwards)
// From rest: driven forwards, w >= 0 and both read J_eff*w' = A - B*w^2, w = W*tanh(t/t0) with
// W = sqrt(A/B), t0 = J_eff/sqrt(A*B); driven backwards (A < 0), the drag gives w = -W*tanh(t/t0)
// (W, t0 from |A|), while the always-backward torque adds to the drive, J_eff*w' = -(|A| + B*w^2),
// w = -W*tan(t/t0): finite at t = 4 s since t0 = 3.4 s puts the pole at pi/2*t0 = 5.4 s.
// The sun inertia takes J_s*a_s = T - F with a_s = (1 + k)*a_c, so F = T - J_s*(1 + k)*a_c.

struct FanCase {
  std::string name;
  double sun_torque;
  bool torque_direction;
};

TEST(PlanetaryFan, CarrierSpeedFollowsTheQuadraticLoadInEachDirection) {
  const double k = kRatio, J_s = kJSun, J_c = 0.8, tau_nominal = -5.0, w_nominal = 10.0;
  const double J_eff = J_c + (1 + k) * (1 + k) * J_s;
  const double B = -tau_nominal / (w_nominal * w_nominal);
  const std::vector<FanCase> cases = {{"drag, driven forwards", kSunTorque, false},
                                      {"drag, driven backwards", -kSunTorque, false},
                                      {"one-way torque, driven forwards", kSunTorque, true},
                                      {"one-way torque, driven backwards", -kSunTorque, true}};
  for (const FanCase& c : cases) {
    SCOPED_TRACE(c.name);
    const double T = c.sun_torque, A = (1 + k) * T;
    const double W = std::sqrt(std::abs(A) / B), t0 = J_eff / std::sqrt(std::abs(A) * B);
    const bool adds_to_drive = c.torque_direction && T < 0;
    const SignalTable sim =
        simulate("planetary_fan.toml", {"torque_command.k=" + std::to_string(T),
                                        std::string("fan.TorqueDirection=") + (c.torque_direction ? "true" : "false")});
    expect_ideal_planetary_invariants(sim, "planetary", k);
    for (std::size_t row = 0; row < sim.rows(); ++row) {
      const double t = sim.time()[row];
      const double w = std::copysign(W, T) * (adds_to_drive ? std::tan(t / t0) : std::tanh(t / t0));
      const double tau_fan = c.torque_direction ? -B * w * w : -B * w * std::abs(w);
      const double F = T - J_s * (1 + k) * (A + tau_fan) / J_eff;
      const double w_scale = W * (adds_to_drive ? std::tan(sim.time().back() / t0) : 1.0);
      EXPECT_NEAR(sim.column("carrier_inertia.w")[row], w, 1e-6 * w_scale) << "t = " << t;
      EXPECT_NEAR(sim.column("fan.w")[row], w, 1e-6 * w_scale) << "t = " << t;
      EXPECT_NEAR(sim.column("fan.tau")[row], tau_fan, 1e-6 * B * w_scale * w_scale) << "t = " << t;
      EXPECT_NEAR(sim.column("fan.flange.tau")[row], -tau_fan, 1e-6 * B * w_scale * w_scale) << "t = " << t;
      EXPECT_NEAR(sim.column("planetary.F")[row], F, 1e-6 * std::abs(T) + 1e-6 * B * w_scale * w_scale) << "t = " << t;
    }
  }
}

}  // namespace

namespace {

// Sun and ring clutched together: the set is one rigid block of J_s + J_r + J_c, so every member
// turns at w = T*t/(J_s + J_r + J_c) with a = dw/dt. With k = 2 the carrier needs 3F = J_c*a and
// the ring J_r*a = -(2F + tau_clutch), so the locked clutch carries tau = -a*(J_r + 2*J_c/3),
// well below its breakaway torque peak*mu*fn = 550 N*m.
TEST(PlanetaryLockedByClutch, TurnsAsOneBlockWithTheLeverDiagramsClutchTorque) {
  const SignalTable sim = simulate("planetary_locked_clutch.toml");
  const double T = 10, Js = 0.1, Jr = 0.5, Jc = 2.0, a = T / (Js + Jr + Jc);
  for (std::size_t k = 0; k < sim.rows(); ++k) {
    const double t = sim.time()[k], w = a * t;
    EXPECT_NEAR(sim.column("sun.w")[k], w, 1e-6 * (1 + w)) << "t = " << t;
    EXPECT_NEAR(sim.column("ring.w")[k], w, 1e-6 * (1 + w)) << "t = " << t;
    EXPECT_NEAR(sim.column("carrier.w")[k], w, 1e-6 * (1 + w)) << "t = " << t;
    EXPECT_NEAR(sim.column("gear.F")[k], Jc * a / 3, 1e-6) << "t = " << t;
    EXPECT_NEAR(sim.column("lockup.tau")[k], -a * (Jr + 2 * Jc / 3), 1e-6) << "t = " << t;
    EXPECT_EQ(sim.column("lockup.mode")[k], 0.0) << "stuck at t = " << t;
  }
}

}  // namespace
