// Events: relations held between zero crossings, discrete variables with pre(), time events.
#include <gtest/gtest.h>

#include <cmath>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "lever_paths.hpp"

namespace lever {
namespace {

struct EventRun {
  std::unique_ptr<Model> model;
  Results results;
  SolverStats stats;
  std::size_t column(const std::string& name) const {
    for (std::size_t s = 0; s < results.names.size(); ++s)
      if (results.names[s] == name) return s;
    ADD_FAILURE() << "no signal " << name;
    return 0;
  }
};

EventRun run(const std::string& netlist) {
  EventRun r;
  r.model = load_model(std::string(LEVER_SOURCE_DIR) + "/tests/models/" + netlist);
  const SimulationOptions options = options_from(r.model->netlist.settings);
  r.results = simulate(*r.model->dae, r.model->system, r.model->layout, options, r.model->observable_variables(),
                       &r.stats);
  return r;
}

TEST(Events, ThermostatSwitchesAtTheAnalyticTimes) {
  EventRun r = run("thermostat.toml");
  const double C = 1000, G = 10, P = 500, Ta = 293.15, low = 300, high = 310, T0 = 320;
  const double tau = C / G, T_inf = Ta + P / G;
  // Cooling from T0 to T_low, then heating from T_low to T_high, then cooling to T_low again.
  const double t_on = tau * std::log((T0 - Ta) / (low - Ta));
  const double t_off = t_on + tau * std::log((T_inf - low) / (T_inf - high));
  const double t_on2 = t_off + tau * std::log((high - Ta) / (low - Ta));
  const auto analytic = [&](double t) {
    if (t < t_on) return Ta + (T0 - Ta) * std::exp(-t / tau);
    if (t < t_off) return T_inf + (low - T_inf) * std::exp(-(t - t_on) / tau);
    if (t < t_on2) return Ta + (high - Ta) * std::exp(-(t - t_off) / tau);
    return T_inf + (low - T_inf) * std::exp(-(t - t_on2) / tau);
  };
  const double t_end = t_on2 + 20;  // before the next switch-off, at t_on2 + (t_off - t_on)
  ASSERT_LT(t_end, 600.0);
  const std::size_t T = r.column("room.T"), on = r.column("room.on");
  for (std::size_t k = 0; k < r.results.rows(); ++k) {
    const double t = r.results.time[k];
    if (t > t_end) break;
    EXPECT_NEAR(r.results.at(k, T), analytic(t), 1e-4) << "t = " << t;
    const bool heating = (t > t_on && t < t_off) || t > t_on2;
    if (std::abs(t - t_on) > 0.5 && std::abs(t - t_off) > 0.5 && std::abs(t - t_on2) > 0.5) {
      EXPECT_EQ(r.results.at(k, on), heating ? 1.0 : 0.0) << "t = " << t;
    }
  }
  EXPECT_GE(r.stats.events, 3);
}

TEST(Events, StepIsATimeEventNotASmearedDiscontinuity) {
  EventRun r = run("step_rc.toml");
  const double V = 2.0, RC = 0.1, t0 = 0.3;
  const std::size_t v = r.column("C1.v");
  for (std::size_t k = 0; k < r.results.rows(); ++k) {
    const double t = r.results.time[k];
    const double expected = t <= t0 ? 0.0 : V * (1 - std::exp(-(t - t0) / RC));
    EXPECT_NEAR(r.results.at(k, v), expected, 1e-6) << "t = " << t;
  }
}

// A pulse is a pair of time events: each 1 ms pulse of ten, 10 s apart, is found however long the
// steps between them grow, and integrates to exactly its width.
TEST(Events, ShortPulsesAreNeverSteppedOver) {
  EventRun r = run("short_pulses.toml");
  const std::size_t y = r.column("count.y");
  for (std::size_t k = 0; k < r.results.rows(); ++k) {
    const double t = r.results.time[k];
    const double pulses_done = t < 5 ? 0 : std::floor((t - 5) / 10) + 1;
    EXPECT_NEAR(r.results.at(k, y), 1e-3 * pulses_done, 1e-9) << "t = " << t;
  }
  EXPECT_GE(r.stats.events, 20);
}

// With nothing to integrate, relations still switch: a pulse on [0.5 + 2n, 1 + 2n).
TEST(Events, ModelWithoutStatesStillSwitches) {
  EventRun r = run("stateless_pulse.toml");
  const std::size_t y = r.column("pulse.y");
  for (std::size_t k = 0; k < r.results.rows(); ++k) {
    const double t = r.results.time[k];
    const double phase = t - 0.5 - 2 * std::floor((t - 0.5) / 2);
    // An output on an edge shows the value just before it (events fire 1e-10 past their edge).
    const bool on = t > 0.5 && phase > 0 && phase <= 0.5;
    EXPECT_EQ(r.results.at(k, y), on ? 1.0 : 0.0) << "t = " << t;
  }
}

TEST(Events, ZenoSwitchingIsReportedAsChattering) {
  try {
    run("coulomb_sign_chatter.toml");
    FAIL() << "expected a chattering report";
  } catch (const SolverError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("chattering"), std::string::npos) << message;
    EXPECT_NE(message.find("block.v >= 0"), std::string::npos) << message;
  }
}

// A relation read only by discrete updates is watched only while some update depends on it: the
// conjunction still switches when its second condition comes true (both relations watched, the
// updates being unknown with either unknown), the disjunction at its first.
TEST(Events, MaskedRelationsStillSwitchConjunctionsAndDisjunctions) {
  EventRun r = run("masked_relations.toml");
  const std::size_t both = r.column("latch.both"), either = r.column("latch.either");
  for (std::size_t k = 0; k < r.results.rows(); ++k) {
    const double t = r.results.time[k];
    EXPECT_EQ(r.results.at(k, both), t > 4 ? 1.0 : 0.0) << "t = " << t;
    EXPECT_EQ(r.results.at(k, either), t > 1 ? 1.0 : 0.0) << "t = " << t;
  }
}

// An open clutch's slip acceleration changes sign with the drive torque, but with no normal force
// none of its relations can change a discrete value: no event stops the integration for them.
TEST(Events, OpenClutchRelationsDoNotStopTheIntegrator) {
  EventRun r = run("open_clutch_oscillating.toml");
  EXPECT_LE(r.stats.events, 3) << "only the start's event iterations";
  // The load stays at rest (nothing transmitted), the shaft follows the sine torque alone.
  const std::size_t load = r.column("load.w"), shaft = r.column("shaft.w");
  for (std::size_t k = 0; k < r.results.rows(); ++k) {
    const double t = r.results.time[k];
    EXPECT_EQ(r.results.at(k, load), 0.0);
    EXPECT_NEAR(r.results.at(k, shaft), 10 * (1 - std::cos(2 * M_PI * t)) / (2 * M_PI), 1e-5) << "t = " << t;
  }
}

}  // namespace
}  // namespace lever
