// Operating points scattered over a machine's efficiency map: each grid node of the loss table a
// shaded tile (its efficiency in a data attribute and a tooltip), contour lines between bands.
#include <cmath>
#include <cstdio>

#include "apps/lever/plot_chrome.hpp"
#include "apps/lever/plot_contours.hpp"
#include "apps/lever/plot_downsample.hpp"
#include "apps/lever/plot_render.hpp"

namespace lever::cli {
namespace {

// Band edges: below 50 %, then finer steps where machines spend their time.
const std::vector<double> kLevels = {0.5, 0.6, 0.7, 0.8, 0.85, 0.88, 0.9, 0.92, 0.94, 0.96};

std::size_t band_of(double efficiency) {
  std::size_t band = 0;
  while (band < kLevels.size() && efficiency >= kLevels[band]) ++band;
  return band;
}

// From pale (poor) through amber to deep green (best), band by band.
std::string band_colour(std::size_t band) {
  struct Rgb {
    double r, g, b;
  };
  const Rgb anchors[] = {{250, 244, 228}, {246, 205, 130}, {150, 205, 130}, {30, 120, 70}};
  const double t = static_cast<double>(band) / kLevels.size() * 3.0;
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(t), 2);
  const double f = t - k;
  const auto mix = [&](double a, double b) { return static_cast<int>(std::lround(a + f * (b - a))); };
  char hex[8];
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x", mix(anchors[k].r, anchors[k + 1].r),
                mix(anchors[k].g, anchors[k + 1].g), mix(anchors[k].b, anchors[k + 1].b));
  return hex;
}

std::string percent(double fraction, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f %%", decimals, 100 * fraction);
  return buffer;
}

// The tile of node k spans half-way to its neighbours (the edge nodes to the grid's edge).
std::pair<double, double> tile(const std::vector<double>& nodes, std::size_t k) {
  const double lo = k == 0 ? nodes[k] : (nodes[k - 1] + nodes[k]) / 2;
  const double hi = k + 1 == nodes.size() ? nodes[k] : (nodes[k] + nodes[k + 1]) / 2;
  return {lo, hi};
}

void draw_tiles(SvgWriter& svg, const Frame& frame, const AxisRange& x, const AxisRange& y, const EfficiencyMap& map) {
  svg.open("g", {{"class", "efficiency-map"}, {"data-table", map.name}});
  for (std::size_t i = 0; i < map.x.size(); ++i)
    for (std::size_t j = 0; j < map.y.size(); ++j) {
      const double eta = map.efficiency[i * map.y.size() + j];
      if (!std::isfinite(eta)) continue;
      const auto [x0, x1] = tile(map.x, i);
      const auto [y0, y1] = tile(map.y, j);
      const double left = frame.x_px(x, x0), top = frame.y_px(y, y1);
      char loss[48];
      std::snprintf(loss, sizeof loss, ", loss %.4g W", map.loss[i * map.y.size() + j]);
      svg.open("rect", {{"class", "map-cell"},
                        {"x", px(left)},
                        {"y", px(top)},
                        {"width", px(frame.x_px(x, x1) - left)},
                        {"height", px(frame.y_px(y, y0) - top)},
                        {"fill", band_colour(band_of(eta))},
                        {"data-u1", exact(map.u1[i])},
                        {"data-u2", exact(map.u2[j])},
                        {"data-loss", exact(map.loss[i * map.y.size() + j])},
                        {"data-efficiency", exact(eta)},
                        {"data-readout", "efficiency " + percent(eta, 1) + loss},
                        {"data-csv-row", exact(map.x[i]) + "," + exact(map.y[j]) + "," + exact(map.u1[i]) + "," +
                                             exact(map.u2[j]) + "," + exact(map.loss[i * map.y.size() + j]) + "," +
                                             exact(eta)}});
      char where[96];
      std::snprintf(where, sizeof where, "(%.4g, %.4g): ", map.x[i], map.y[j]);
      svg.text("title", {}, where + percent(eta, 1));
      svg.close();
    }
  svg.close();
}

void draw_contours(SvgWriter& svg, const Frame& frame, const AxisRange& x, const AxisRange& y,
                   const EfficiencyMap& map) {
  svg.open("g", {{"class", "contours"}, {"fill", "none"}, {"stroke", "#4a4a4a"}, {"stroke-width", "0.7"}});
  // Along zero speed or zero torque the efficiency drops to 0 within one grid step: every level
  // would crowd into those cells, so the contours leave them out (the shading still shows them).
  std::vector<double> away_from_zero = map.efficiency;
  for (std::size_t i = 0; i < map.u1.size(); ++i)
    for (std::size_t j = 0; j < map.u2.size(); ++j)
      if (map.u1[i] * map.u2[j] == 0) away_from_zero[i * map.u2.size() + j] = std::nan("");
  for (double level : kLevels) {
    const std::vector<Segment> segments = contour_segments(map.x, map.y, away_from_zero, level);
    if (segments.empty()) continue;
    std::string d;
    for (const Segment& s : segments)
      d += "M" + px(frame.x_px(x, s.x0)) + " " + px(frame.y_px(y, s.y0)) + "L" + px(frame.x_px(x, s.x1)) + " " +
           px(frame.y_px(y, s.y1));
    svg.empty("path", {{"class", "contour"}, {"data-level", exact(level)}, {"d", d}});
    const Segment& mid = segments[segments.size() / 2];
    svg.text("text",
             {{"class", "contour-label"}, {"x", px(frame.x_px(x, mid.x0))}, {"y", px(frame.y_px(y, mid.y0))},
              {"font-size", "9"}, {"fill", "#333333"}, {"stroke", "none"}},
             percent(level, 0));
  }
  svg.close();
}

void draw_key(SvgWriter& svg, double left, double top, double height) {
  svg.open("g", {{"class", "efficiency-key"}});
  svg.text("text", {{"x", px(left)}, {"y", px(top - 8)}}, "efficiency");
  const double h = height / (kLevels.size() + 1);
  for (std::size_t band = 0; band <= kLevels.size(); ++band) {
    const double row = top + height - (band + 1) * h;  // best at the top
    svg.empty("rect", {{"x", px(left)}, {"y", px(row)}, {"width", "14"}, {"height", px(h)},
                       {"fill", band_colour(band)}, {"stroke", "#999999"}, {"stroke-width", "0.5"}});
    const std::string label = band == 0 ? "< " + percent(kLevels[0], 0) : ">= " + percent(kLevels[band - 1], 0);
    svg.text("text", {{"x", px(left + 18)}, {"y", px(row + h / 2 + 4)}, {"font-size", "10"}}, label);
  }
  svg.close();
}

}  // namespace

void render_map(SvgWriter& svg, const MapFigure& figure, double height, bool nested, double y) {
  const bool shaded = !figure.map.empty();
  const Frame frame{80, 62, kPlotWidth - 80 - (shaded ? 110 : 30), height - 62 - 50};
  std::vector<double> xs = figure.points.x, ys = figure.points.y;
  xs.insert(xs.end(), figure.map.x.begin(), figure.map.x.end());
  ys.insert(ys.end(), figure.map.y.begin(), figure.map.y.end());
  for (const Curve& c : figure.limits) {
    xs.insert(xs.end(), c.x.begin(), c.x.end());
    ys.insert(ys.end(), c.y.begin(), c.y.end());
  }
  const AxisRange x = nice_range(xs, 10), yaxis = nice_range(ys, 8);
  open_plot(svg, figure.title, kPlotWidth, height, nested, y,
            {{"data-kind", "map"},
             {"data-csv-header", figure.x_label + "|" + figure.y_label + "|u1 (SI)|u2 (SI)|loss [W]|efficiency"}});
  if (shaded) draw_tiles(svg, frame, x, yaxis, figure.map);
  draw_axes(svg, frame, x, yaxis, nullptr, figure.x_label, figure.y_label, "");
  if (shaded) {
    draw_contours(svg, frame, x, yaxis, figure.map);
    draw_key(svg, frame.left + frame.width + 16, frame.top + 16, frame.height - 16);
  }
  for (const Curve& c : figure.limits) {
    std::string points;
    for (std::size_t k = 0; k < c.x.size(); ++k)
      points += (points.empty() ? "" : " ") + px(frame.x_px(x, c.x[k])) + "," + px(frame.y_px(yaxis, c.y[k]));
    svg.empty("polyline", {{"class", "limit"}, {"points", points}, {"fill", "none"}, {"stroke", "#111111"},
                           {"stroke-width", "1.5"}});
  }
  std::vector<double> cx, cy;
  for (std::size_t k = 0; k < figure.points.x.size(); ++k) {
    cx.push_back(frame.x_px(x, figure.points.x[k]));
    cy.push_back(frame.y_px(yaxis, figure.points.y[k]));
  }
  const std::string colour = series_colour(0);
  svg.open("g", {{"class", "points"}, {"data-series", figure.points.label}, {"fill", colour},
                 {"fill-opacity", "0.5"}, {"stroke", "none"}});
  for (std::size_t k : scatter_points(cx, cy))
    svg.empty("circle", {{"class", "point"}, {"cx", px(cx[k])}, {"cy", px(cy[k])}, {"r", "2.5"}});
  svg.close();
  std::vector<LegendItem> legend = {{figure.points.label, colour, Mark::Dot}};
  if (!figure.limits.empty()) legend.push_back({figure.limits[0].label, "#111111", Mark::Line});
  draw_legend(svg, frame.left, 46, legend);
  svg.close();
}

}  // namespace lever::cli
