// One compiled model, several runs at once: each DaeContext holds its run's parameters, event
// state and tape workspaces, and the CompiledDae they share is only read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "support/run_lever.hpp"

namespace lever {
namespace {

Results run_with(const Model& model, const std::string& parameter, double value) {
  DaeContext run(*model.dae);
  run.set_parameter(model.dae->find_parameter(parameter), value);
  return simulate(run, options_from(model.netlist.settings), model.observable_variables());
}

void expect_identical(const Results& a, const Results& b, const std::string& what) {
  ASSERT_EQ(a.time, b.time) << what;
  ASSERT_EQ(a.values.size(), b.values.size()) << what;
  for (std::size_t k = 0; k < a.values.size(); ++k) ASSERT_EQ(a.values[k], b.values[k]) << what << ", value " << k;
}

// Two threads, two masses, one compiled i3 on the first 300 s of its UDDS (events: brake
// blending, the pack's thermal hysteresis): each run equals the same run alone, to the bit.
TEST(DaeContext, TwoThreadsOnOneCompiledVehicleEachMatchTheirSerialRun) {
  const auto model = load_model(test::source_path("models/bmw_i3.toml"));
  model->netlist.settings.stop_time = 300.0;
  const Results serial_light = run_with(*model, "body.m", 1300.0);
  const Results serial_heavy = run_with(*model, "body.m", 1700.0);
  Results light, heavy;
  std::thread a([&] { light = run_with(*model, "body.m", 1300.0); });
  std::thread b([&] { heavy = run_with(*model, "body.m", 1700.0); });
  a.join();
  b.join();
  expect_identical(light, serial_light, "m = 1300 kg");
  expect_identical(heavy, serial_heavy, "m = 1700 kg");
  EXPECT_NE(light.values, heavy.values);  // the mass reached the run
}

TEST(DaeContext, TwoThreadsOnOneCompiledRcEachMatchTheirSerialRunAndTheClosedForm) {
  const auto model = load_model(test::test_model("rc_discharge.toml"));
  const Results serial_fast = run_with(*model, "resistor.R", 500.0);
  const Results serial_slow = run_with(*model, "resistor.R", 4000.0);
  Results fast, slow;
  std::thread a([&] { fast = run_with(*model, "resistor.R", 500.0); });
  std::thread b([&] { slow = run_with(*model, "resistor.R", 4000.0); });
  a.join();
  b.join();
  expect_identical(fast, serial_fast, "R = 500");
  expect_identical(slow, serial_slow, "R = 4000");
  const std::size_t v = static_cast<std::size_t>(
      std::find(fast.names.begin(), fast.names.end(), "capacitor.v") - fast.names.begin());
  ASSERT_LT(v, fast.names.size());
  const std::size_t last = fast.rows() - 1;
  EXPECT_NEAR(fast.at(last, v), 10.0 * std::exp(-fast.time[last] / 0.5), 1e-6);
  EXPECT_NEAR(slow.at(last, v), 10.0 * std::exp(-slow.time[last] / 4.0), 1e-6);
}

}  // namespace
}  // namespace lever
