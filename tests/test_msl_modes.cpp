// MSL examples with friction modes (tests/reference/msl/): continuous signals stay inside the
// Modelica tube, mode and start flags equal the reference away from its switches, and every
// switch of the reference happens.
// Brake (Translational.Examples.Brake): two masses at 1 m/s braked from t = 0.1 s with a sliding
// force of 0.5*2 N; by hand they decelerate at 1 m/s^2, stop at t = 1.1 s after 0.1 + 0.5 m and
// stay stuck. LossyGearDemo1: a gear of efficiency 0.5 that rolls backward, sticks, rolls forward,
// sticks and rolls backward again.
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "tests/support/mode_check.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/tube.hpp"

namespace lever {
namespace {

struct ExampleRun {
  test::SignalTable sim, ref;
  double interval = 0;
};

// Each example simulated once for all its tests.
const ExampleRun& run_of(const std::string& example) {
  static std::map<std::string, std::unique_ptr<ExampleRun>> runs;
  auto& run = runs[example];
  if (!run) {
    const std::string netlist = test::source_path("models/msl/" + example + ".toml");
    run = std::make_unique<ExampleRun>();
    run->sim = test::to_signal_table(test::simulate_netlist(netlist));
    run->ref = test::read_signal_csv(test::source_path("tests/reference/msl/" + example + ".csv"));
    run->interval = load_model(netlist)->netlist.settings.interval;
  }
  return *run;
}

class MslModes : public ::testing::TestWithParam<std::string> {};

TEST_P(MslModes, ContinuousSignalsStayInsideTheTube) {
  const ExampleRun& r = run_of(GetParam());
  for (std::size_t c = 1; c < r.ref.names.size(); ++c) {
    const std::string& name = r.ref.names[c];
    if (test::is_discrete_signal(name)) continue;
    ASSERT_TRUE(r.sim.has(name)) << name;
    const test::WorstPoint w = test::worst_point(r.ref, r.sim, name);
    EXPECT_LE(w.ratio, 1.0) << name << " leaves the tube: worst ratio " << w.ratio << " at t = " << w.time;
  }
}

TEST_P(MslModes, ModesEqualTheReferenceAwayFromSwitches) {
  const ExampleRun& r = run_of(GetParam());
  test::expect_modes_equal_away_from_switches(r.ref, r.sim, r.interval);
  for (std::size_t c = 1; c < r.ref.names.size(); ++c)
    if (r.ref.names[c].find(".mode") != std::string::npos)
      test::expect_every_reference_switch(r.ref, r.sim, r.ref.names[c], r.interval);
}

INSTANTIATE_TEST_SUITE_P(Msl, MslModes, ::testing::Values("Brake", "LossyGearDemo1"));

TEST(MslBrake, DeceleratesUniformlyAndStaysStuck) {
  const test::SignalTable& sim = run_of("Brake").sim;
  for (const std::string mass : {"mass1", "mass2"}) {
    for (double t : {0.05, 0.5, 1.0}) {
      const double v = t < 0.1 ? 1.0 : 1.0 - (t - 0.1);
      EXPECT_NEAR(test::interpolate(sim.time(), sim.column(mass + ".v"), t), v, 1e-6) << mass << " at " << t;
    }
    EXPECT_NEAR(sim.column(mass + ".s").back(), 0.6, 1e-6) << mass;
    EXPECT_NEAR(sim.column(mass + ".v").back(), 0.0, 1e-6) << mass;
  }
  EXPECT_EQ(sim.column("brake.mode").back(), 0.0) << "stuck";
  EXPECT_EQ(sim.column("brake1.mode").back(), 0.0) << "stuck";
}

}  // namespace
}  // namespace lever
