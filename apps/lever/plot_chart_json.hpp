// A LineFigure as the JSON the page script reads (plot_page.js): its spec (titles, axes, series,
// units, bands) and its data, columns [x, series...] with null for a missing sample.
#pragma once
#include <string>

#include "apps/lever/plot_figure.hpp"

namespace lever::cli {

// Safe inside <script type="application/json">: no "<" is written as such.
std::string chart_spec_json(const LineFigure& figure);
// Every sample (the page thins only what it draws): x written to round-trip, the series to a
// float's precision (7 significant digits), so the CSV the page exports is the data.
// A curve with fewer y than x samples is missing the rest (null). Throws std::logic_error when the
// curves do not share the first curve's x.
std::string chart_data_json(const LineFigure& figure);

}  // namespace lever::cli
