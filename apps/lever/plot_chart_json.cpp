#include "apps/lever/plot_chart_json.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/json_text.hpp"

namespace lever::cli {
namespace {

// JSON's string, with "<" escaped so that "</script>" in a name cannot end the element.
std::string string_json(const std::string& text) {
  std::string out;
  for (char c : json_string(text)) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buffer[32];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);  // shortest round trip
}

// A series value to the precision of a float (7 significant digits, what a chart or a sensor
// resolves), which halves the page; values a float cannot hold keep the double's digits.
void append_value(std::string& out, double v) {
  const float f = static_cast<float>(v);
  if (!std::isfinite(v) || !std::isfinite(f) || (f == 0 && v != 0)) return append_number(out, v);
  char buffer[32];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, f).ptr);
}

void append_column(std::string& out, const std::vector<double>& values, bool exact) {
  out += '[';
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) out += ',';
    if (exact) append_number(out, values[k]);
    else append_value(out, values[k]);
  }
  out += ']';
}

std::string axis_json(const std::string& label, const std::string& unit) {
  return "{\"label\":" + string_json(label) + ",\"unit\":" + string_json(unit) + "}";
}

std::string series_json(const Curve& c, int axis, const std::string& unit) {
  return "{\"label\":" + string_json(c.label) + ",\"unit\":" + string_json(unit) + ",\"axis\":" +
         std::to_string(axis) + ",\"role\":\"" + (c.reference ? "reference" : "line") + "\"}";
}

}  // namespace

std::string chart_spec_json(const LineFigure& f) {
  std::string out = "{\"title\":" + string_json(f.title) + ",\"group\":" + string_json(f.group) +
                    ",\"scatter\":" + (f.scatter ? "true" : "false") + ",\"x\":" + axis_json(f.x_label, f.x_unit) +
                    ",\"axes\":[" + axis_json(f.y_label, f.y_unit);
  if (!f.right.empty()) out += "," + axis_json(f.right_label, f.right_unit);
  out += "],\"series\":[";
  bool first = true;
  for (const auto* curves : {&f.left, &f.right})
    for (const Curve& c : *curves) {
      out += (first ? "" : ",") + series_json(c, curves == &f.right, curves == &f.right ? f.right_unit : f.y_unit);
      first = false;
    }
  out += "],\"bands\":[";
  for (std::size_t k = 0; k < f.bands.size(); ++k) {
    out += k ? ",[" : "[";
    append_number(out, f.bands[k].first);
    out += ',';
    append_number(out, f.bands[k].second);
    out += ']';
  }
  return out + "]}";
}

const std::vector<double>& chart_x(const LineFigure& f) {
  static const std::vector<double> none;
  const Curve* first = !f.left.empty() ? &f.left.front() : !f.right.empty() ? &f.right.front() : nullptr;
  return first ? first->x : none;
}

std::string chart_x_json(const std::vector<double>& x) {
  std::string out;
  append_column(out, x, true);
  return out;
}

std::string chart_series_json(const LineFigure& f) {
  const std::vector<double>& x = chart_x(f);
  std::string out = "[";
  for (const auto* curves : {&f.left, &f.right})
    for (const Curve& c : *curves) {
      if (c.x != x)
        throw std::logic_error("chart '" + f.title + "': curve '" + c.label + "' does not share the x of the first");
      std::vector<double> y = c.y;  // a curve with fewer samples (none recorded) is missing the rest
      y.resize(x.size(), std::numeric_limits<double>::quiet_NaN());
      out += out.size() > 1 ? "," : "";
      append_column(out, y, false);
    }
  return out + "]";
}

}  // namespace lever::cli
