// The analytic iteration matrix dF/dy + cj*dF/dy' of a compiled DAE against central finite
// differences of its residual, at one point (y, y').
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/compile.hpp"

namespace lever::test {

// h: the difference step for y_j (y'_j moves by cj*h, as in IDA's iteration matrix).
inline void expect_jacobian_matches_differences(const DaeContext& dae, double t, const std::vector<double>& y,
                                                const std::vector<double>& yp, double cj, double h,
                                                const std::string& where) {
  const std::size_t n = dae.size(), ns = dae.states();
  const SparsePattern& p = dae.jacobian_pattern();
  std::vector<double> values(p.nnz());
  dae.jacobian(t, y.data(), yp.data(), cj, values.data());
  std::vector<double> analytic(n * n, 0.0);  // column-major
  for (int c = 0; c < p.cols; ++c)
    for (int k = p.col_start[c]; k < p.col_start[c + 1]; ++k) analytic[c * n + p.row[k]] = values[k];
  std::vector<double> plus(n), minus(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto perturbed = [&](double sign, std::vector<double>& r) {
      std::vector<double> y2 = y, yp2 = yp;
      y2[j] += sign * h;
      if (j < ns) yp2[j] += sign * cj * h;
      dae.residual(t, y2.data(), yp2.data(), r.data());
    };
    perturbed(+1, plus);
    perturbed(-1, minus);
    for (std::size_t i = 0; i < n; ++i) {
      const double fd = (plus[i] - minus[i]) / (2 * h);
      EXPECT_NEAR(analytic[j * n + i], fd, 1e-5 * (1.0 + std::abs(fd))) << where << ": entry (" << i << ", " << j << ")";
    }
  }
}

}  // namespace lever::test
