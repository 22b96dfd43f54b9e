// The analytic Jacobian dF/dy + cj*dF/dy' must equal central finite differences of the residual.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/model.hpp"

namespace lever {
namespace {

void expect_jacobian_matches_differences(const std::string& netlist) {
  auto model = load_model(std::string(LEVER_SOURCE_DIR) + "/" + netlist);
  const CompiledDae& dae = *model->dae;
  const std::size_t n = dae.size(), ns = dae.states();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> y(n), yp(n);
  for (auto& v : y) v = uniform(rng);
  for (auto& v : yp) v = uniform(rng);
  const double t = 0.3, cj = 250.0;

  const SparsePattern& p = dae.jacobian_pattern();
  std::vector<double> values(p.nnz());
  dae.jacobian(t, y.data(), yp.data(), cj, values.data());
  std::vector<double> analytic(n * n, 0.0);  // column-major
  for (int c = 0; c < p.cols; ++c)
    for (int k = p.col_start[c]; k < p.col_start[c + 1]; ++k) analytic[c * n + p.row[k]] = values[k];

  std::vector<double> plus(n), minus(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-6 * (1.0 + std::abs(y[j]));
    // Perturb y_j, and y'_j by cj*h as IDA's iteration matrix does (y' = cj*y + ...).
    auto perturbed = [&](double sign, std::vector<double>& r) {
      std::vector<double> y2 = y, yp2 = yp;
      y2[j] += sign * h;
      if (j < ns) yp2[j] += sign * cj * h;
      dae.residual(t, y2.data(), yp2.data(), r.data());
    };
    perturbed(+1, plus);
    perturbed(-1, minus);
    for (std::size_t i = 0; i < n; ++i) {
      const double fd = (plus[i] - minus[i]) / (2 * h);
      EXPECT_NEAR(analytic[j * n + i], fd, 1e-5 * (1.0 + std::abs(fd))) << netlist << ": entry (" << i << ", " << j << ")";
    }
  }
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
