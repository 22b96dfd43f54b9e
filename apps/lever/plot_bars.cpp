// A [summary] group as horizontal bars from zero, each labelled with its value.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/lever/plot_chrome.hpp"
#include "apps/lever/plot_render.hpp"

namespace lever::cli {
namespace {
constexpr double kTop = 62, kBottom = 50, kRow = 26;

double name_margin(const BarFigure& figure) {
  std::size_t longest = 0;
  for (const std::string& n : figure.names) longest = std::max(longest, n.size());
  return std::clamp(24 + 7.0 * longest, 80.0, 300.0);
}
}  // namespace

double bars_height(const BarFigure& figure) { return kTop + kRow * figure.names.size() + kBottom; }

void render_bars(SvgWriter& svg, const BarFigure& figure, double height, bool nested, double y) {
  const double left = name_margin(figure);
  const Frame frame{left, kTop, kPlotWidth - left - 90, height - kTop - kBottom};
  std::vector<double> values = figure.values;
  values.push_back(0);  // bars start at zero
  const AxisRange x = nice_range(values, 8);
  // The category axis: one unit per bar, the first at the top.
  AxisRange rows;
  rows.lo = 0;
  rows.hi = static_cast<double>(figure.names.size());
  rows.step = 1;
  open_plot(svg, figure.title, kPlotWidth, height, nested, y,
            {{"data-kind", "bars"}, {"data-csv-header", "entry|" + figure.value_label}});
  draw_axes(svg, frame, x, rows, nullptr, figure.value_label, "", "");
  const double zero = frame.x_px(x, 0);
  svg.open("g", {{"class", "bars"}});
  for (std::size_t k = 0; k < figure.names.size(); ++k) {
    const double value = figure.values[k];
    const double end = frame.x_px(x, std::isfinite(value) ? value : 0);
    const double top = frame.top + k * kRow + 5;
    svg.empty("rect", {{"class", "bar"},
                       {"data-name", figure.names[k]},
                       {"data-value", exact(value)},
                       {"data-readout", figure.names[k] + " " + exact(value)},
                       {"data-csv-row", figure.names[k] + "," + exact(value)},
                       {"x", px(std::min(zero, end))},
                       {"y", px(top)},
                       {"width", px(std::abs(end - zero))},
                       {"height", px(kRow - 10)},
                       {"fill", value < 0 ? series_colour(1) : series_colour(0)}});
    svg.text("text", {{"x", px(frame.left - 8)}, {"y", px(top + kRow / 2 - 1)}, {"text-anchor", "end"}},
             figure.names[k]);
    // A round-off residue (1e-19 MJ of clutch slip) reads as 0; data-value keeps it exact.
    const bool negligible = std::abs(value) < 1e-9 * (x.hi - x.lo);
    char label[32];
    std::snprintf(label, sizeof label, "%.4g", negligible ? 0.0 : value);
    // Right of the bar, or of zero for a negative one: the names stay clear on the left.
    svg.text("text",
             {{"class", "bar-value"}, {"x", px(std::max(zero, end) + 4)}, {"y", px(top + kRow / 2 - 1)},
              {"font-size", "11"}},
             label);
  }
  svg.close();
  svg.close();
}

}  // namespace lever::cli
