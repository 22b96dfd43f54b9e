// MSL CoupledClutches (tests/reference/msl/CoupledClutches.csv): three friction clutches that
// engage, lock, break away and release. Continuous signals must stay inside the Modelica tube;
// mode and start flags must equal the reference except within one output interval of one of
// the reference's own switches (the switch instant itself is not on the output grid).
#include <gtest/gtest.h>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/mode_check.hpp"
#include "tests/support/tube.hpp"

namespace lever {
namespace {

using test::is_discrete_signal;

class CoupledClutches : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto model = load_model(test::source_path("models/msl/CoupledClutches.toml"));
    const Settings& s = model->netlist.settings;
    const SimulationOptions options = options_from(s);
    sim_ = new test::SignalTable(test::to_signal_table(
        simulate(*model->dae, model->system, model->layout, options, model->observable_variables(), &stats_)));
    ref_ = new test::SignalTable(test::read_signal_csv(test::source_path("tests/reference/msl/CoupledClutches.csv")));
    interval_ = s.interval;
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete ref_;
  }
  static test::SignalTable* sim_;
  static test::SignalTable* ref_;
  static SolverStats stats_;
  static double interval_;
};
test::SignalTable* CoupledClutches::sim_ = nullptr;
test::SignalTable* CoupledClutches::ref_ = nullptr;
SolverStats CoupledClutches::stats_;
double CoupledClutches::interval_ = 0;

TEST_F(CoupledClutches, ContinuousSignalsStayInsideTheTube) {
  for (std::size_t c = 1; c < ref_->names.size(); ++c) {
    const std::string& name = ref_->names[c];
    if (is_discrete_signal(name)) continue;
    ASSERT_TRUE(sim_->has(name)) << name;
    const test::WorstPoint w = test::worst_point(*ref_, *sim_, name);
    EXPECT_LE(w.ratio, 1.0) << name << " leaves the tube: worst ratio " << w.ratio << " at t = " << w.time << " (sim "
                            << w.simulated << ", reference " << w.expected << ")";
  }
}

TEST_F(CoupledClutches, ModesEqualTheReferenceAwayFromSwitches) {
  test::expect_modes_equal_away_from_switches(*ref_, *sim_, interval_);
}

TEST_F(CoupledClutches, EveryReferenceSwitchHappens) {
  // Clutch 1 locks at 0.79 s, breaks away at 0.83 s, locks and breaks away again, then is
  // released at 1.25 s; clutch 2 engages at 0.4 s and locks at 0.71 s; clutch 3 at 0.9 / 1.14 s.
  for (const std::string name : {"clutch1.mode", "clutch2.mode", "clutch3.mode"})
    test::expect_every_reference_switch(*ref_, *sim_, name, interval_);
  EXPECT_GT(stats_.events, 5);
}

// Each event re-initializes IDA, whose KLU module would analyse the sparsity pattern again; the
// pattern covers every mode, so one analysis must serve the whole run.
TEST_F(CoupledClutches, OneSymbolicFactorizationServesEveryMode) {
  auto model = load_model(test::source_path("models/msl/CoupledClutches.toml"));
  SimulationOptions options = options_from(model->netlist.settings);
  options.linear_solver = LinearSolver::Klu;
  SolverStats stats;
  const Results klu = simulate(*model->dae, model->system, model->layout, options, model->observable_variables(), &stats);
  EXPECT_GT(stats.events, 10);  // the clutches' mode switches (13)
  EXPECT_GT(stats.factorizations, stats.events);
  EXPECT_EQ(stats.symbolic_analyses, 1);
  // The same trajectory as a dense LU run, within the integration tolerance.
  options.linear_solver = LinearSolver::Dense;
  const test::SignalTable dense = test::to_signal_table(
      simulate(*model->dae, model->system, model->layout, options, model->observable_variables(), nullptr));
  const test::SignalTable sparse = test::to_signal_table(klu);
  for (const char* name : {"J1.w", "J2.w", "J3.w", "J4.w"}) {
    const auto& a = sparse.column(name);
    const auto& b = dense.column(name);
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_NEAR(a[k], b[k], 1e-4) << name << " at row " << k;
  }
}

}  // namespace
}  // namespace lever
