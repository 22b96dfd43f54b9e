// When IDA cannot continue, the error names the time, the step size and the variable at fault.
#include <gtest/gtest.h>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "lever_paths.hpp"

namespace lever {
namespace {

TEST(SolverFailure, NamesTimeStepAndVariable) {
  auto model = load_model(std::string(LEVER_SOURCE_DIR) + "/tests/models/blow_up.toml");
  SimulationOptions options;
  options.stop_time = 2.0;
  try {
    simulate(*model->dae, model->system, model->layout, options, model->observable_variables());
    FAIL() << "integrating past the blow-up at t = 1 must fail";
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    // x = 1/(1 - t) is finite before t = 1: the failure time must be just below 1.
    const auto at = msg.find("t = ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double t = std::stod(msg.substr(at + 4));
    EXPECT_GT(t, 0.9) << msg;
    EXPECT_LE(t, 1.0) << msg;
    EXPECT_NE(msg.find("step size"), std::string::npos) << msg;
    EXPECT_NE(msg.find("blow.x"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace lever
