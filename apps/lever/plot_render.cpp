#include "apps/lever/plot_render.hpp"

#include <stdexcept>

namespace lever::cli {
namespace {
constexpr double kMapHeight = 520;
constexpr double kHeatHeight = 440;
}  // namespace

double figure_height(const Figure& figure) {
  if (std::holds_alternative<MapFigure>(figure)) return kMapHeight;
  if (std::holds_alternative<HeatFigure>(figure)) return kHeatHeight;
  if (const auto* bars = std::get_if<BarFigure>(&figure)) return bars_height(*bars);
  throw std::logic_error("a time series is a chart of the page, not an SVG figure");
}

void render_figure(SvgWriter& svg, const Figure& figure, bool nested, double y) {
  const double height = figure_height(figure);
  if (const auto* map = std::get_if<MapFigure>(&figure)) render_map(svg, *map, height, nested, y);
  if (const auto* bars = std::get_if<BarFigure>(&figure)) render_bars(svg, *bars, height, nested, y);
  if (const auto* heat = std::get_if<HeatFigure>(&figure)) render_heat(svg, *heat, height, nested, y);
}

}  // namespace lever::cli
