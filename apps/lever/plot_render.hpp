// One figure as one <svg> element: time series, operating points over an efficiency map, bars,
// a heat map.
#pragma once
#include "apps/lever/plot_figure.hpp"
#include "apps/lever/svg_writer.hpp"

namespace lever::cli {

// The height the figure is drawn at (bars grow with their count); the width is kPlotWidth.
double figure_height(const Figure& figure);

// Writes the figure's <svg>; `nested` places it at (0, y) inside a stacked file.
void render_figure(SvgWriter& svg, const Figure& figure, bool nested = false, double y = 0);

// The kinds, one file each.
void render_lines(SvgWriter& svg, const LineFigure& figure, double height, bool nested, double y);
void render_map(SvgWriter& svg, const MapFigure& figure, double height, bool nested, double y);
void render_bars(SvgWriter& svg, const BarFigure& figure, double height, bool nested, double y);
double bars_height(const BarFigure& figure);
void render_heat(SvgWriter& svg, const HeatFigure& figure, double height, bool nested, double y);

}  // namespace lever::cli
