#include "apps/lever/plot_downsample.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace lever::cli {

std::vector<std::size_t> scatter_points(const std::vector<double>& px, const std::vector<double>& py, double cell,
                                        std::size_t limit) {
  std::set<std::pair<long, long>> occupied;
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < px.size() && k < py.size(); ++k) {
    if (!std::isfinite(px[k]) || !std::isfinite(py[k])) continue;
    const std::pair<long, long> at{std::lround(std::floor(px[k] / cell)), std::lround(std::floor(py[k] / cell))};
    if (occupied.insert(at).second) kept.push_back(k);
  }
  if (kept.size() <= limit) return kept;
  std::vector<std::size_t> out;
  const std::size_t stride = (kept.size() + limit - 1) / limit;
  for (std::size_t k = 0; k < kept.size(); k += stride) out.push_back(kept[k]);
  return out;
}

}  // namespace lever::cli
