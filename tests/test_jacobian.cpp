// The analytic Jacobian dF/dy + cj*dF/dy' must equal central finite differences of the residual.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/model.hpp"
#include "tests/support/jacobian_check.hpp"
#include "lever_paths.hpp"

namespace lever {
namespace {

void expect_jacobian_matches_differences(const std::string& netlist) {
  auto model = load_model(std::string(LEVER_SOURCE_DIR) + "/" + netlist);
  const std::size_t n = model->dae->size();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> y(n), yp(n);
  for (auto& v : y) v = uniform(rng);
  for (auto& v : yp) v = uniform(rng);
  // h = 1e-6 (the values are of order 1)
  test::expect_jacobian_matches_differences(DaeContext(*model->dae), 0.3, y, yp, 250.0, 1e-6, netlist);
}

TEST(Jacobian, MatchesFiniteDifferencesFirst) { expect_jacobian_matches_differences("models/msl/First.toml"); }

TEST(Jacobian, MatchesFiniteDifferencesSeriesResonance) {
  expect_jacobian_matches_differences("models/msl/SeriesResonance.toml");
}

TEST(Jacobian, MatchesFiniteDifferencesNonlinearModel) {
  expect_jacobian_matches_differences("tests/models/nonlinear_drag.toml");
}

}  // namespace
}  // namespace lever
