// Time series on one or two y axes (solid on the left axis, dashed on the right), with x ranges
// shaded behind them.
#include <algorithm>
#include <cmath>
#include <string>

#include "apps/lever/plot_chrome.hpp"
#include "apps/lever/plot_downsample.hpp"
#include "apps/lever/plot_render.hpp"

namespace lever::cli {
namespace {

std::vector<double> every_value(const std::vector<Curve>& curves, bool x) {
  std::vector<double> out;
  for (const Curve& c : curves) out.insert(out.end(), (x ? c.x : c.y).begin(), (x ? c.x : c.y).end());
  return out;
}

// One polyline per run of samples: a missing sample (NaN) between two drawn points is a gap.
void draw_curve(SvgWriter& svg, const Frame& frame, const AxisRange& x, const AxisRange& y, const Curve& curve,
                const std::string& colour, const char* axis) {
  std::vector<std::size_t> missing_before(curve.y.size() + 1, 0);  // non-finite samples in [0, k)
  for (std::size_t k = 0; k < curve.y.size(); ++k)
    missing_before[k + 1] = missing_before[k] + (std::isfinite(curve.y[k]) ? 0 : 1);
  std::vector<std::string> runs(1);
  std::size_t previous = 0;
  for (std::size_t k : line_points(curve.y)) {
    if (!runs.back().empty() && missing_before[k] != missing_before[previous]) runs.emplace_back();
    if (!runs.back().empty()) runs.back() += ' ';
    runs.back() += px(frame.x_px(x, curve.x[k])) + "," + px(frame.y_px(y, curve.y[k]));
    previous = k;
  }
  for (const std::string& points : runs) {
    Attributes a = {{"class", "series"}, {"data-series", curve.label}, {"data-axis", axis},
                    {"points", points},  {"fill", "none"},              {"stroke", colour},
                    {"stroke-width", "1.6"}, {"stroke-linejoin", "round"}};
    if (std::string(axis) == "right") a.push_back({"stroke-dasharray", "6 3"});
    svg.empty("polyline", a);
  }
}

// Under the grid and the curves, so both stay readable; data-x0/x1 keep the range exactly.
void draw_bands(SvgWriter& svg, const Frame& frame, const AxisRange& x,
                const std::vector<std::pair<double, double>>& bands) {
  if (bands.empty()) return;
  svg.open("g", {{"class", "bands"}, {"fill", "#f2b134"}, {"fill-opacity", "0.3"}, {"stroke", "none"}});
  for (const auto& [x0, x1] : bands) {
    const double left = frame.x_px(x, std::clamp(x0, x.lo, x.hi)), right = frame.x_px(x, std::clamp(x1, x.lo, x.hi));
    svg.empty("rect", {{"class", "band"}, {"data-x0", exact(x0)}, {"data-x1", exact(x1)}, {"x", px(left)},
                       {"y", px(frame.top)}, {"width", px(right - left)}, {"height", px(frame.height)}});
  }
  svg.close();
}

}  // namespace

void render_lines(SvgWriter& svg, const LineFigure& figure, double height, bool nested, double y) {
  const bool two_axes = !figure.right.empty();
  const Frame frame{80, 62, kPlotWidth - 80 - (two_axes ? 80 : 30), height - 62 - 50};
  std::vector<double> times = every_value(figure.left, true);
  const std::vector<double> right_times = every_value(figure.right, true);
  times.insert(times.end(), right_times.begin(), right_times.end());
  const AxisRange x = nice_range(times, 10);
  const AxisRange left = nice_range(every_value(figure.left, false));
  const AxisRange right = nice_range(every_value(figure.right, false));
  open_plot(svg, figure.title, kPlotWidth, height, nested, y);
  draw_bands(svg, frame, x, figure.bands);
  draw_axes(svg, frame, x, left, two_axes ? &right : nullptr, figure.x_label, figure.y_label, figure.right_label);
  std::vector<LegendItem> legend;
  std::size_t colour = 0;
  for (const Curve& c : figure.left) {
    draw_curve(svg, frame, x, left, c, series_colour(colour), "left");
    legend.push_back({c.label, series_colour(colour++), Mark::Line});
  }
  for (const Curve& c : figure.right) {
    draw_curve(svg, frame, x, right, c, series_colour(colour), "right");
    legend.push_back({c.label + " (right axis)", series_colour(colour++), Mark::Dashed});
  }
  draw_legend(svg, frame.left, 46, legend);
  svg.close();
}

}  // namespace lever::cli
