#include "apps/lever/plot_page.hpp"

#include "apps/lever/plot_assets.hpp"
#include "apps/lever/plot_chart_json.hpp"
#include "apps/lever/plot_render.hpp"

namespace lever::cli {
namespace {

// Inline <script> text must not close its element early.
std::string script_safe(std::string_view code) {
  std::string out(code);
  for (std::size_t at; (at = out.find("</script")) != std::string::npos;) out.replace(at, 2, "<\\/");
  return out;
}

// Right after each figure: the page script takes the element before it.
constexpr const char* kAdd = "<script>leverPage.add()</script>\n";

const char* kind_of(const Figure& figure) {
  if (std::holds_alternative<MapFigure>(figure)) return "map";
  if (std::holds_alternative<HeatFigure>(figure)) return "heat";
  return "bars";
}

std::string title_of(const Figure& figure) {
  return std::visit([](const auto& f) { return f.title; }, figure);
}

// The title (an SVG figure draws its own) and the place for the page script's buttons.
void caption(SvgWriter& html, const std::string& title) {
  html.open("figcaption");
  html.text("span", {{"class", "title"}}, title);
  html.text("span", {{"class", "tools"}}, "");
  html.close();
}

void svg_chart(SvgWriter& html, const Figure& figure) {
  html.open("figure", {{"class", std::string("chart svg ") + kind_of(figure)}, {"data-title", title_of(figure)}});
  caption(html, "");
  render_figure(html, figure);
  html.text("div", {{"class", "readout"}}, "");
  html.close();
}

}  // namespace

ChartPage::ChartPage(const std::string& title, const PageLook& look) {
  raw("<!DOCTYPE html>\n");
  open("html", {{"lang", "en"}});
  open("head");
  empty("meta", {{"charset", "utf-8"}});
  text("title", {}, title);
  open("style");
  raw(std::string(uplot_css()) + "\n" + std::string(page_css()) + "\n" + look.extra_css + "\n");
  if (look.still) raw(":root{--static-height:" + px(look.figure_px) + "px}\n");
  close();
  // Before the figures, so each is drawn as soon as it is read (plot_page.js, leverPage.add).
  raw("<script>" + script_safe(uplot_js()) + "</script>\n");
  raw("<script>" + script_safe(page_js()) + "</script>\n");
  close();
  open("body", look.still ? Attributes{{"class", "static"}} : Attributes{});
}

void ChartPage::figure(const LineFigure& f) {
  const std::vector<double>& x = chart_x(f);
  if (x_columns_ == 0 || x != last_x_) {
    raw("<script type=\"application/json\" class=\"chart-x\">" + chart_x_json(x) + "</script>\n");
    last_x_ = x;
    ++x_columns_;
  }
  open("figure", {{"class", "chart lines"}, {"data-title", f.title}, {"data-group", f.group},
                  {"data-x", std::to_string(x_columns_ - 1)}});
  caption(*this, f.title);
  raw("<script type=\"application/json\" class=\"chart-spec\">" + chart_spec_json(f) + "</script>\n");
  raw("<script type=\"application/json\" class=\"chart-data\">" + chart_series_json(f) + "</script>\n");
  text("div", {{"class", "plot-area"}}, "");
  text("p", {{"class", "hint"}},
       "Drag across to zoom, wheel to zoom about the cursor, shift-drag to pan, double-click to reset; "
       "click a legend entry to hide or show its series.");
  close();
  raw(kAdd);
}

void ChartPage::figure(const Figure& figure) {
  if (const auto* lines = std::get_if<LineFigure>(&figure)) return ChartPage::figure(*lines);
  svg_chart(*this, figure);
  raw(kAdd);
}

const std::string& ChartPage::finish() {
  raw("<script>leverPage.done()</script>\n");
  close();
  close();
  return str();
}

}  // namespace lever::cli
