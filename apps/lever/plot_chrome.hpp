// What every plot has around its data: the <svg> element, title, frame, ticks, axis labels, legend.
#pragma once
#include <string>
#include <vector>

#include "apps/lever/plot_axis.hpp"
#include "apps/lever/svg_writer.hpp"

namespace lever::cli {

inline constexpr double kPlotWidth = 900;

// Opens the plot's <svg> (class "plot", its title as the first text, class "title"). Nested in a
// stacked file when `nested`, at (0, y). `extra` adds attributes (data-kind, data-csv-header for
// the page script). The caller closes it.
void open_plot(SvgWriter& svg, const std::string& title, double width, double height, bool nested, double y,
               const Attributes& extra = {});

// Grid lines, the frame and the tick labels of both axes, and their labels. The frame is a
// <rect class="frame"> carrying the ranges drawn (data-x-lo, data-x-hi, data-y-lo, data-y-hi and,
// with a right axis, data-y2-lo, data-y2-hi), from which a reader maps pixels back to values.
void draw_axes(SvgWriter& svg, const Frame& frame, const AxisRange& x, const AxisRange& y, const AxisRange* right,
               const std::string& x_label, const std::string& y_label, const std::string& right_label);

enum class Mark { Line, Dashed, Dot, Box };

struct LegendItem {
  std::string label;
  std::string colour;
  Mark mark = Mark::Line;
};

// One row of legend items from (x, y), left to right.
void draw_legend(SvgWriter& svg, double x, double y, const std::vector<LegendItem>& items);

// A colour for the k-th series, told apart from its neighbours.
const std::string& series_colour(std::size_t k);

}  // namespace lever::cli
