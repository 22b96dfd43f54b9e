// The browser code every HTML page of lever carries inline, so the file opens offline: uPlot
// (web/package.json) and the page's own script and style. Compiled in by cmake/plot_assets.cmake.
#pragma once
#include <string_view>

namespace lever::cli {

std::string_view uplot_js();
std::string_view uplot_css();
std::string_view page_js();   // apps/lever/plot_page.js
std::string_view page_css();  // apps/lever/plot_page.css

}  // namespace lever::cli
