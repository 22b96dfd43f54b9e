#include "apps/lever/plot_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "apps/lever/plot_page.hpp"
#include "apps/lever/plot_png.hpp"
#include "apps/lever/plot_render.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace lever::cli {
namespace {

constexpr double kStillWidth = 1000;

// The height of every figure of a still page: the tallest kind it holds, with caption and legend.
double still_figure_px(const PlotPage& page) {
  double px = 440;
  for (const Figure& f : page.figures)
    if (!std::holds_alternative<LineFigure>(f)) px = std::max(px, figure_height(f) + 50);
  return px;
}

std::string extension_of(const std::string& path) { return std::filesystem::path(path).extension().string(); }

void summary_table(SvgWriter& html, const PlotPage& page) {
  if (page.summary.empty()) return;
  html.text("h2", {}, "Summary");
  html.open("table", {{"class", "summary"}});
  html.open("tr");
  for (const char* head : {"entry", "value", "unit", "doc"}) html.text("th", {}, head);
  html.close();
  for (std::size_t k = 0; k < page.summary.size(); ++k) {
    const SummaryEntry& e = page.summary[k];
    char value[32];
    std::snprintf(value, sizeof value, "%.6g", page.summary_values[k]);
    html.open("tr");
    html.text("td", {}, e.name);
    html.text("td", {{"class", "value"}}, value);
    html.text("td", {}, e.unit);
    html.text("td", {}, e.doc);
    html.close();
  }
  html.close();
}

}  // namespace

void check_plot_path(const std::string& path, const std::string& option) {
  const std::string ext = extension_of(path);
  if (ext != ".html" && ext != ".png")
    throw InputError(option + " '" + path + "': unknown extension '" + ext + "'; expected .html or .png");
}

std::string plot_html(const PlotPage& page, bool still) {
  PageLook look;
  look.still = still;
  look.figure_px = still_figure_px(page);
  ChartPage html(page.model + " - lever", look);
  html.text("h1", {}, page.model);
  if (!page.subtitle.empty()) html.text("p", {}, page.subtitle);
  for (const Figure& figure : page.figures) html.figure(figure);
  if (!still) summary_table(html, page);
  return html.finish();
}

void write_plot_file(const std::string& path, const PlotPage& page) {
  check_plot_path(path);
  if (extension_of(path) == ".png") {
    // The heading, then one fixed-height box per figure (plot_page.css, body.static).
    const double height = 110 + page.figures.size() * (still_figure_px(page) + 18);
    write_page_png(plot_html(page, true), kStillWidth, height, path);
    return;
  }
  const std::string text = plot_html(page);
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace lever::cli
