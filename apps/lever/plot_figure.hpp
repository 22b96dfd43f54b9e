// What one plot shows, in display units, ready to draw: the renderer knows nothing of models.
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace lever::cli {

struct Curve {
  std::string label;
  std::vector<double> x, y;  // same length; non-finite points are skipped when drawn
  // What the others are compared with (a target, a measurement): drawn wide, light and dashed
  // under them, so a line that follows it closely stays visible.
  bool reference = false;
};

// Series over one x (time unless `scatter`), drawn by the page's charting library
// (plot_page.js): every curve of one figure shares the x samples of the first.
struct LineFigure {
  std::string title;
  std::string x_label = "time", x_unit = "s";
  std::string y_label, y_unit, right_label, right_unit;  // an axis reads "LABEL [UNIT]"
  std::vector<Curve> left, right;  // right empty: one y axis
  std::vector<std::pair<double, double>> bands;  // x ranges shaded behind the curves (flagged windows)
  std::string group = "time";  // figures of one group zoom, pan and hover together; "" alone
  bool scatter = false;        // points against an x that is not time (sorted by x), no lines
};

// A loss map's efficiency at each grid node, for the shading under the operating points.
struct EfficiencyMap {
  std::string name;                 // "mgb.loss"
  std::vector<double> x, y;         // grid nodes in display units, increasing
  std::vector<double> u1, u2;       // the same nodes as the table's inputs (SI)
  std::vector<double> loss;         // row-major: loss[i * y.size() + j] at (x[i], y[j]), W
  std::vector<double> efficiency;   // same layout, in [0, 1]; NaN beyond the limit or where power and loss are 0
  bool empty() const { return x.empty(); }
};

struct MapFigure {
  std::string title, x_label, y_label, points_label;
  Curve points;  // the operating points
  EfficiencyMap map;
  std::vector<Curve> limits;  // the torque-limit curve, +tau_max and -tau_max
};

struct BarFigure {
  std::string title, value_label;
  std::vector<std::string> names;
  std::vector<double> values;
};

// A value per cell of a rectangular grid (a residual binned over an operating region), shaded on a
// scale symmetric about zero; cells without data are left blank.
struct HeatFigure {
  std::string title, x_label, y_label, value_label;
  std::vector<double> x_edges, y_edges;  // increasing; cells between consecutive edges
  std::vector<double> values;            // values[i * (y_edges.size() - 1) + j]; NaN: no data
  std::vector<std::size_t> counts;       // samples behind each value, same layout
};

using Figure = std::variant<LineFigure, MapFigure, BarFigure, HeatFigure>;

}  // namespace lever::cli
