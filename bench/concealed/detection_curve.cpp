#include "bench/concealed/detection_curve.hpp"

#include <algorithm>
#include <cmath>

namespace lever::concealed {

DetectionCurve detection_curve(std::vector<CurveCase> cases, bool grows, double share) {
  DetectionCurve d;
  d.cases = static_cast<int>(cases.size());
  std::sort(cases.begin(), cases.end(), [&](const CurveCase& a, const CurveCase& b) {
    return grows ? a.size > b.size : a.size < b.size;  // strongest first
  });
  int named = 0;
  std::size_t longest = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    named += cases[k].named;
    if (named >= share * static_cast<double>(k + 1) - 1e-9) longest = k + 1;
  }
  d.named = named;
  if (longest == 0) return d;
  const CurveCase& weakest = cases[longest - 1];
  d.threshold = weakest.size;
  d.at_or_above = static_cast<int>(longest);
  d.whole_range = longest == cases.size();
  d.moved_pct = weakest.moved_pct;
  for (std::size_t k = 0; k < longest; ++k)
    if (cases[k].energy_after) d.energy_after = std::max(d.energy_after.value_or(0.0), std::abs(*cases[k].energy_after));
  return d;
}

}  // namespace lever::concealed
