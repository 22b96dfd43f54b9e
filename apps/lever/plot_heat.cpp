// A heat map: one shaded cell per grid cell with data, on a colour scale symmetric about zero
// (blue below, red above), so the sign of a residual reads at a glance.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/lever/plot_chrome.hpp"
#include "apps/lever/plot_render.hpp"

namespace lever::cli {
namespace {

// t in [-1, 1]: white at 0, to blue at -1 and red at +1.
std::string diverging_colour(double t) {
  t = std::clamp(t, -1.0, 1.0);
  const double end[3] = {t < 0 ? 33.0 : 178.0, t < 0 ? 102.0 : 24.0, t < 0 ? 172.0 : 43.0};
  const double f = std::abs(t);
  const auto mix = [&](double to) { return static_cast<int>(std::lround(255 + f * (to - 255))); };
  char hex[8];
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x", mix(end[0]), mix(end[1]), mix(end[2]));
  return hex;
}

std::string value_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

void draw_key(SvgWriter& svg, double left, double top, double height, double magnitude, const std::string& label) {
  constexpr int kSteps = 10;
  svg.open("g", {{"class", "heat-key"}});
  svg.text("text", {{"x", px(left)}, {"y", px(top - 8)}}, label);
  const double h = height / kSteps;
  for (int k = 0; k < kSteps; ++k) {
    const double t = 1 - (k + 0.5) * 2.0 / kSteps;  // +1 at the top
    svg.empty("rect", {{"x", px(left)}, {"y", px(top + k * h)}, {"width", "14"}, {"height", px(h)},
                       {"fill", diverging_colour(t)}, {"stroke", "#999999"}, {"stroke-width", "0.5"}});
  }
  for (double t : {1.0, 0.0, -1.0})
    svg.text("text", {{"x", px(left + 18)}, {"y", px(top + (1 - t) / 2 * height + 4)}, {"font-size", "10"}},
             value_text(t * magnitude));
  svg.close();
}

}  // namespace

void render_heat(SvgWriter& svg, const HeatFigure& figure, double height, bool nested, double y) {
  const Frame frame{80, 62, kPlotWidth - 80 - 120, height - 62 - 50};
  const AxisRange x = nice_range(figure.x_edges, 10), yaxis = nice_range(figure.y_edges, 8);
  double magnitude = 0;
  for (double v : figure.values)
    if (std::isfinite(v)) magnitude = std::max(magnitude, std::abs(v));
  if (magnitude == 0) magnitude = 1;  // all zero (or empty): any scale shows white
  const std::size_t ny = figure.y_edges.size() < 2 ? 0 : figure.y_edges.size() - 1;
  open_plot(svg, figure.title, kPlotWidth, height, nested, y,
            {{"data-kind", "heat"},
             {"data-csv-header", figure.x_label + " from|to|" + figure.y_label + " from|to|" + figure.value_label +
                                     "|samples"}});
  svg.open("g", {{"class", "heat-map"}});
  for (std::size_t i = 0; i + 1 < figure.x_edges.size(); ++i)
    for (std::size_t j = 0; j < ny; ++j) {
      const double v = figure.values[i * ny + j];
      if (!std::isfinite(v)) continue;
      const double left = frame.x_px(x, figure.x_edges[i]), top = frame.y_px(yaxis, figure.y_edges[j + 1]);
      const std::size_t count = figure.counts.empty() ? 0 : figure.counts[i * ny + j];
      const std::string readout =
          value_text(v) + " " + figure.value_label + " (" + std::to_string(count) + " samples)";
      svg.open("rect", {{"class", "heat-cell"},
                        {"x", px(left)},
                        {"y", px(top)},
                        {"width", px(frame.x_px(x, figure.x_edges[i + 1]) - left)},
                        {"height", px(frame.y_px(yaxis, figure.y_edges[j]) - top)},
                        {"fill", diverging_colour(v / magnitude)},
                        {"data-value", exact(v)},
                        {"data-count", std::to_string(count)},
                        {"data-readout", readout},
                        {"data-csv-row", exact(figure.x_edges[i]) + "," + exact(figure.x_edges[i + 1]) + "," +
                                             exact(figure.y_edges[j]) + "," + exact(figure.y_edges[j + 1]) + "," +
                                             exact(v) + "," + std::to_string(count)}});
      svg.text("title", {}, readout);
      svg.close();
    }
  svg.close();
  draw_axes(svg, frame, x, yaxis, nullptr, figure.x_label, figure.y_label, "");
  draw_key(svg, frame.left + frame.width + 16, frame.top + 16, frame.height - 16, magnitude, figure.value_label);
  svg.close();
}

}  // namespace lever::cli
