// The HTML pages lever writes (simulate --plot, lever plot, diagnose's report): one self-contained
// file with uPlot and the page's script inline (plot_assets.hpp), nothing fetched. Time series
// become interactive charts (plot_page.js); maps, heat maps and bars stay SVG, with a read-out.
#pragma once
#include <string>

#include "apps/lever/plot_figure.hpp"
#include "apps/lever/svg_writer.hpp"

namespace lever::cli {

struct PageLook {
  std::string extra_css;  // the page's own rules, after the charts'
  // A still picture for `--png`: no buttons, every figure the same height (`figure_px`) so the
  // page's height is known before it is drawn.
  bool still = false;
  double figure_px = 430;
};

// <!DOCTYPE html>, <html>, <head> (title, styles), and opens <body>.
void open_page(SvgWriter& html, const std::string& title, const PageLook& look = {});

// One <figure class="chart ..."> per figure.
void write_figure(SvgWriter& html, const Figure& figure);

// The scripts (uPlot, then the page's), and closes <body> and <html>.
void close_page(SvgWriter& html);

}  // namespace lever::cli
