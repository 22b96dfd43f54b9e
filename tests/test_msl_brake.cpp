// MSL Translational.Examples.Brake (tests/reference/msl/Brake.csv): two masses at 1 m/s braked
// from t = 0.1 s with a sliding force of 0.5*2 N. Continuous signals stay inside the Modelica tube,
// modes equal the reference away from its switches; by hand: the masses decelerate at 1 m/s^2,
// stop at t = 1.1 s after 0.1 + 0.5 m and then stay stuck (the brake holds them at rest).
#include <gtest/gtest.h>

#include "tests/support/mode_check.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/tube.hpp"

namespace lever {
namespace {

class MslBrake : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string netlist = test::source_path("models/msl/Brake.toml");
    sim_ = new test::SignalTable(test::to_signal_table(test::simulate_netlist(netlist)));
    ref_ = new test::SignalTable(test::read_signal_csv(test::source_path("tests/reference/msl/Brake.csv")));
    interval_ = load_model(netlist)->netlist.settings.interval;
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete ref_;
  }
  static test::SignalTable* sim_;
  static test::SignalTable* ref_;
  static double interval_;
};
test::SignalTable* MslBrake::sim_ = nullptr;
test::SignalTable* MslBrake::ref_ = nullptr;
double MslBrake::interval_ = 0;

TEST_F(MslBrake, ContinuousSignalsStayInsideTheTube) {
  for (std::size_t c = 1; c < ref_->names.size(); ++c) {
    const std::string& name = ref_->names[c];
    if (test::is_discrete_signal(name)) continue;
    const test::WorstPoint w = test::worst_point(*ref_, *sim_, name);
    EXPECT_LE(w.ratio, 1.0) << name << " leaves the tube: worst ratio " << w.ratio << " at t = " << w.time;
  }
}

TEST_F(MslBrake, ModesEqualTheReferenceAwayFromSwitches) {
  test::expect_modes_equal_away_from_switches(*ref_, *sim_, interval_);
  for (const std::string name : {"brake.mode", "brake1.mode"}) test::expect_every_reference_switch(*ref_, *sim_, name, interval_);
}

TEST_F(MslBrake, DeceleratesUniformlyAndStaysStuck) {
  for (const std::string mass : {"mass1", "mass2"}) {
    for (double t : {0.05, 0.5, 1.0}) {
      const double v = t < 0.1 ? 1.0 : 1.0 - (t - 0.1);
      EXPECT_NEAR(test::interpolate(sim_->time(), sim_->column(mass + ".v"), t), v, 1e-6) << mass << " at " << t;
    }
    EXPECT_NEAR(sim_->column(mass + ".s").back(), 0.6, 1e-6) << mass;
    EXPECT_NEAR(sim_->column(mass + ".v").back(), 0.0, 1e-6) << mass;
  }
  EXPECT_EQ(sim_->column("brake.mode").back(), 0.0) << "stuck";
  EXPECT_EQ(sim_->column("brake1.mode").back(), 0.0) << "stuck";
}

}  // namespace
}  // namespace lever
