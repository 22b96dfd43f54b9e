// A LineFigure as the JSON the page script reads (plot_page.js): its spec (titles, axes, series,
// units, bands) and its data, columns [x, series...] with null for a missing sample.
#pragma once
#include <string>

#include "apps/lever/plot_figure.hpp"

namespace lever::cli {

// Safe inside <script type="application/json">: no "<" is written as such.
std::string chart_spec_json(const LineFigure& figure);
// Every sample (the page thins only what it draws): the x column written to round-trip (shared by
// the charts of a page that have the same x), the series [[y...], ...] to a float's precision (7
// significant digits), so the CSV the page exports is the data. A curve with fewer y than x
// samples is missing the rest (null). Throws std::logic_error when the curves do not share the
// first curve's x.
const std::vector<double>& chart_x(const LineFigure& figure);
std::string chart_x_json(const std::vector<double>& x);
std::string chart_series_json(const LineFigure& figure);

}  // namespace lever::cli
