// Fewer points, same picture: 10^5 operating points over a map drawn with a few thousand circles.
// (Time series are thinned by the page's charting library, per pixel column, for display only.)
#pragma once
#include <cstddef>
#include <vector>

namespace lever::cli {

// Indices of the scattered points to draw: one per occupied cell of `cell` pixels (the first
// to land in it), then every k-th of those when more than `limit` remain. px and py are pixel
// coordinates; non-finite points are left out.
std::vector<std::size_t> scatter_points(const std::vector<double>& px, const std::vector<double>& py, double cell = 1.0,
                                        std::size_t limit = 2000);

}  // namespace lever::cli
