#include "diagnose/elevation_over_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lever::diagnose {

namespace {

// Linear in `x` through the points (xs, ys), held beyond the ends; xs non-decreasing.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const std::size_t k = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin();
  const double span = xs[k] - xs[k - 1];
  return span > 0.0 ? ys[k - 1] + (x - xs[k - 1]) / span * (ys[k] - ys[k - 1]) : ys[k];
}

}  // namespace

std::vector<double> elevation_over_distance(const std::vector<double>& time, const std::vector<double>& speed,
                                            const std::vector<double>& elevation, double step) {
  if (!(step > 0.0) || time.size() < 2) return elevation;
  std::vector<double> present_time, present_z;
  for (std::size_t k = 0; k < time.size(); ++k)
    if (!std::isnan(elevation[k])) {
      present_time.push_back(time[k]);
      present_z.push_back(elevation[k]);
    }
  if (present_time.empty()) return std::vector<double>(time.size(), std::numeric_limits<double>::quiet_NaN());

  const auto at_rest_if_missing = [&](std::size_t k) { return std::isnan(speed[k]) ? 0.0 : speed[k]; };
  std::vector<double> s(time.size(), 0.0);
  for (std::size_t k = 1; k < time.size(); ++k)
    s[k] = s[k - 1] + 0.5 * (at_rest_if_missing(k) + at_rest_if_missing(k - 1)) * (time[k] - time[k - 1]);

  // a node every `step` metres, and one at the end: the elevation when the car first reaches it
  std::vector<double> node_s, node_z;
  std::size_t k = 0;
  for (double next = 0.0;; next += step) {
    const bool last = next >= s.back();
    const double at = last ? s.back() : next;
    while (k + 1 < s.size() && s[k + 1] < at) ++k;
    const double span = k + 1 < s.size() ? s[k + 1] - s[k] : 0.0;
    const double t = span > 0.0 ? time[k] + (at - s[k]) / span * (time[k + 1] - time[k]) : time[k];
    node_s.push_back(at);
    node_z.push_back(interpolate(present_time, present_z, last ? time.back() : t));
    if (last) break;
  }
  std::vector<double> out(time.size());
  for (std::size_t j = 0; j < time.size(); ++j) out[j] = interpolate(node_s, node_z, s[j]);
  return out;
}

}  // namespace lever::diagnose
