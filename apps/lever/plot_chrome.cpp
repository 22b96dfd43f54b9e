#include "apps/lever/plot_chrome.hpp"

namespace lever::cli {

const std::string& series_colour(std::size_t k) {
  static const std::vector<std::string> colours = {"#1c5fa8", "#d4511e", "#2b8a3e", "#8e3ba8",
                                                   "#b8860b", "#0f7c8c", "#c2185b", "#5d6d7e"};
  return colours[k % colours.size()];
}

void open_plot(SvgWriter& svg, const std::string& title, double width, double height, bool nested, double y,
               const Attributes& extra) {
  Attributes a = {{"class", "plot"}};
  a.insert(a.end(), extra.begin(), extra.end());
  if (nested) {
    a.push_back({"x", "0"});
    a.push_back({"y", px(y)});
  } else {
    a.push_back({"xmlns", "http://www.w3.org/2000/svg"});
  }
  a.insert(a.end(), {{"width", px(width)},
                     {"height", px(height)},
                     {"viewBox", "0 0 " + px(width) + " " + px(height)},
                     {"font-family", "Helvetica, Arial, sans-serif"},
                     {"font-size", "12"}});
  svg.open("svg", a);
  svg.empty("rect", {{"x", "0"}, {"y", "0"}, {"width", px(width)}, {"height", px(height)}, {"fill", "#ffffff"}});
  svg.text("text", {{"class", "title"}, {"x", "16"}, {"y", "24"}, {"font-size", "16"}, {"font-weight", "bold"}},
           title);
}

void draw_axes(SvgWriter& svg, const Frame& frame, const AxisRange& x, const AxisRange& y, const AxisRange* right,
               const std::string& x_label, const std::string& y_label, const std::string& right_label) {
  const double bottom = frame.top + frame.height, right_edge = frame.left + frame.width;
  // Faint dark lines rather than light grey ones: they show over a shaded map as well as on white.
  svg.open("g", {{"class", "grid"}, {"stroke", "#000000"}, {"stroke-opacity", "0.1"}, {"stroke-width", "1"}});
  for (double t : x.ticks) {
    const double p = frame.x_px(x, t);
    svg.empty("line", {{"x1", px(p)}, {"y1", px(frame.top)}, {"x2", px(p)}, {"y2", px(bottom)}});
  }
  for (double t : y.ticks) {
    const double p = frame.y_px(y, t);
    svg.empty("line", {{"x1", px(frame.left)}, {"y1", px(p)}, {"x2", px(right_edge)}, {"y2", px(p)}});
  }
  svg.close();
  Attributes a = {{"class", "frame"},
                  {"x", px(frame.left)},
                  {"y", px(frame.top)},
                  {"width", px(frame.width)},
                  {"height", px(frame.height)},
                  {"fill", "none"},
                  {"stroke", "#555555"},
                  {"data-x-lo", exact(x.lo)},
                  {"data-x-hi", exact(x.hi)},
                  {"data-y-lo", exact(y.lo)},
                  {"data-y-hi", exact(y.hi)}};
  if (right) a.insert(a.end(), {{"data-y2-lo", exact(right->lo)}, {"data-y2-hi", exact(right->hi)}});
  svg.empty("rect", a);
  svg.open("g", {{"class", "ticks"}, {"fill", "#333333"}});
  for (double t : x.ticks)
    svg.text("text", {{"x", px(frame.x_px(x, t))}, {"y", px(bottom + 16)}, {"text-anchor", "middle"}},
             tick_label(t, x.step));
  for (double t : y.ticks)
    svg.text("text", {{"x", px(frame.left - 6)}, {"y", px(frame.y_px(y, t) + 4)}, {"text-anchor", "end"}},
             tick_label(t, y.step));
  if (right)
    for (double t : right->ticks)
      svg.text("text", {{"x", px(right_edge + 6)}, {"y", px(frame.y_px(*right, t) + 4)}, {"text-anchor", "start"}},
               tick_label(t, right->step));
  svg.close();
  svg.text("text",
           {{"class", "x-label"}, {"x", px(frame.left + frame.width / 2)}, {"y", px(bottom + 36)},
            {"text-anchor", "middle"}},
           x_label);
  const double middle = frame.top + frame.height / 2;
  if (!y_label.empty()) {
    const double at = frame.left - 58;
    svg.text("text",
             {{"class", "y-label"}, {"x", px(at)}, {"y", px(middle)}, {"text-anchor", "middle"},
              {"transform", "rotate(-90 " + px(at) + " " + px(middle) + ")"}},
             y_label);
  }
  if (right && !right_label.empty()) {
    const double at = right_edge + 58;
    svg.text("text",
             {{"class", "y2-label"}, {"x", px(at)}, {"y", px(middle)}, {"text-anchor", "middle"},
              {"transform", "rotate(90 " + px(at) + " " + px(middle) + ")"}},
             right_label);
  }
}

void draw_legend(SvgWriter& svg, double x, double y, const std::vector<LegendItem>& items) {
  svg.open("g", {{"class", "legend"}});
  for (const LegendItem& item : items) {
    switch (item.mark) {
      case Mark::Line:
      case Mark::Dashed: {
        Attributes a = {{"x1", px(x)}, {"y1", px(y - 4)}, {"x2", px(x + 22)}, {"y2", px(y - 4)},
                        {"stroke", item.colour}, {"stroke-width", "2"}};
        if (item.mark == Mark::Dashed) a.push_back({"stroke-dasharray", "6 3"});
        svg.empty("line", a);
        break;
      }
      case Mark::Dot:
        svg.empty("circle", {{"cx", px(x + 11)}, {"cy", px(y - 4)}, {"r", "3"}, {"fill", item.colour}});
        break;
      case Mark::Box:
        svg.empty("rect", {{"x", px(x + 4)}, {"y", px(y - 10)}, {"width", "14"}, {"height", "12"}, {"fill", item.colour}});
        break;
    }
    svg.text("text", {{"x", px(x + 28)}, {"y", px(y)}}, item.label);
    x += 28 + 7.0 * item.label.size() + 18;  // a rough width of the label at 12 px
  }
  svg.close();
}

}  // namespace lever::cli
