// min |r + J x|^2 over a box lo <= x <= hi, for the few columns a candidate fit has (at most a
// dozen with the calibration of the model's own parameters): an active-set method on the normal
// equations, exact for this convex problem whatever the collinearity of the columns.
#pragma once
#include <vector>

namespace lever::diagnose {

struct BoxSolution {
  std::vector<double> x;
  double cost = 0.0;  // |r + J x|^2
};

BoxSolution box_least_squares(const std::vector<double>& r, const std::vector<const std::vector<double>*>& columns,
                              const std::vector<double>& lo, const std::vector<double>& hi);

// r + J x
std::vector<double> apply_step(const std::vector<double>& r, const std::vector<const std::vector<double>*>& columns,
                               const std::vector<double>& x);

}  // namespace lever::diagnose
