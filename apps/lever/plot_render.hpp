// The figures drawn as SVG by lever itself, because no charting library does them: operating
// points over an efficiency map (shading and contours), bars, a heat map. Time series are charts
// of the page's library instead (plot_page.hpp).
#pragma once
#include "apps/lever/plot_figure.hpp"
#include "apps/lever/svg_writer.hpp"

namespace lever::cli {

// The height the figure is drawn at (bars grow with their count); the width is kPlotWidth.
double figure_height(const Figure& figure);

// Writes the figure's <svg>; `nested` places it at (0, y) inside an enclosing <svg>. Throws
// std::logic_error for a LineFigure.
void render_figure(SvgWriter& svg, const Figure& figure, bool nested = false, double y = 0);

// The kinds, one file each.
void render_map(SvgWriter& svg, const MapFigure& figure, double height, bool nested, double y);
void render_bars(SvgWriter& svg, const BarFigure& figure, double height, bool nested, double y);
double bars_height(const BarFigure& figure);
void render_heat(SvgWriter& svg, const HeatFigure& figure, double height, bool nested, double y);

}  // namespace lever::cli
