// The file `lever simulate --plot` and `lever plot` write: an HTML page (the figures as charts,
// then the summary table), self-contained, or a still PNG of it (headless Chromium, plot_png.hpp).
#pragma once
#include <string>
#include <vector>

#include "apps/lever/plot_figure.hpp"
#include "core/summary.hpp"

namespace lever::cli {

struct PlotPage {
  std::string model;
  std::string subtitle;  // "lever simulate, 0 s to 1369 s"
  std::vector<Figure> figures;
  std::vector<SummaryEntry> summary;
  std::vector<double> summary_values;
};

// Throws InputError naming the path unless it ends in .html or .png (`option` names the flag).
void check_plot_path(const std::string& path, const std::string& option = "--plot");

// `still`: for a picture, no buttons, every figure one height (plot_page.hpp).
std::string plot_html(const PlotPage& page, bool still = false);

// By the extension, written atomically (InputError for an unwritable path).
void write_plot_file(const std::string& path, const PlotPage& page);

}  // namespace lever::cli
