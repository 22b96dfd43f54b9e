#include "apps/lever/plot_render.hpp"

namespace lever::cli {
namespace {
constexpr double kLinesHeight = 360;
constexpr double kMapHeight = 520;
constexpr double kHeatHeight = 440;
}  // namespace

double figure_height(const Figure& figure) {
  if (std::holds_alternative<LineFigure>(figure)) return kLinesHeight;
  if (std::holds_alternative<MapFigure>(figure)) return kMapHeight;
  if (std::holds_alternative<HeatFigure>(figure)) return kHeatHeight;
  return bars_height(std::get<BarFigure>(figure));
}

void render_figure(SvgWriter& svg, const Figure& figure, bool nested, double y) {
  const double height = figure_height(figure);
  if (const auto* lines = std::get_if<LineFigure>(&figure)) render_lines(svg, *lines, height, nested, y);
  if (const auto* map = std::get_if<MapFigure>(&figure)) render_map(svg, *map, height, nested, y);
  if (const auto* bars = std::get_if<BarFigure>(&figure)) render_bars(svg, *bars, height, nested, y);
  if (const auto* heat = std::get_if<HeatFigure>(&figure)) render_heat(svg, *heat, height, nested, y);
}

}  // namespace lever::cli
