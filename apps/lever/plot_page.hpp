// The HTML pages lever writes (simulate --plot, lever plot, diagnose's report): one self-contained
// file with uPlot and the page's script inline (plot_assets.hpp), nothing fetched. Time series
// become interactive charts (plot_page.js); maps, heat maps and bars stay SVG, with a read-out.
#pragma once
#include <string>
#include <vector>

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

// A page being written: markup through the SvgWriter it is, figures through figure(). Opens with
// <!DOCTYPE html>, <html>, <head> (title, styles, uPlot and the page's script) and <body>.
class ChartPage : public SvgWriter {
 public:
  explicit ChartPage(const std::string& title, const PageLook& look = {});

  // One <figure class="chart ..."> per figure. Charts with the x of the chart before share its
  // column in the page (a report's panels of one recording).
  void figure(const Figure& figure);
  void figure(const LineFigure& figure);

  // The page script's last call, </body></html>, and the page's text.
  const std::string& finish();

 private:
  std::vector<double> last_x_;
  int x_columns_ = 0;
};

}  // namespace lever::cli
