// Reading lever's HTML pages in tests (plot_page.cpp): the markup without script text, the charts'
// JSON (spec, series, shared x columns) and a line chart's columns.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace lever::test {

// The page without the text of its <script> elements (JavaScript and JSON are not markup).
inline std::string without_script_text(std::string doc) {
  for (std::size_t at = doc.find("<script"); at != std::string::npos; at = doc.find("<script", at + 1)) {
    const std::size_t open_end = doc.find('>', at) + 1, close = doc.find("</script>", open_end);
    doc.erase(open_end, close - open_end);
  }
  return doc;
}

// The text of every <script> element of class `cls` (the chart spec or data JSON), in order.
inline std::vector<std::string> script_texts(const std::string& doc, const std::string& cls) {
  std::vector<std::string> out;
  const std::string start = "<script type=\"application/json\" class=\"" + cls + "\">";
  for (std::size_t at = doc.find(start); at != std::string::npos; at = doc.find(start, at + 1)) {
    const std::size_t from = at + start.size();
    out.push_back(doc.substr(from, doc.find("</script>", from) - from));
  }
  return out;
}

// A chart's data, [[x...], [y...], ...]: numbers and null (NaN), as plot_chart_json.cpp writes them.
inline std::vector<std::vector<double>> data_columns(const std::string& json) {
  std::vector<std::vector<double>> out;
  std::size_t at = 1;  // past the outer '['
  while ((at = json.find('[', at)) != std::string::npos) {
    const std::size_t end = json.find(']', at);
    std::vector<double>& column = out.emplace_back();
    for (std::size_t p = at + 1; p < end;) {
      const std::size_t comma = std::min(json.find(',', p), end);
      const std::string cell = json.substr(p, comma - p);
      column.push_back(cell == "null" ? NAN : std::strtod(cell.c_str(), nullptr));
      p = comma + 1;
    }
    at = end + 1;
  }
  return out;
}

// Line chart k's columns [x, y...]: its series, after the x column it names (data-x), which the
// charts of one x share.
inline std::vector<std::vector<double>> chart_columns(const std::string& html, std::size_t k) {
  std::size_t at = 0;
  for (std::size_t n = 0; n <= k; ++n) at = html.find("<figure class=\"chart lines\"", n ? at + 1 : 0);
  if (at == std::string::npos) return {};
  const std::size_t x_at = html.find("data-x=\"", at) + 8;
  const std::size_t x_index = std::strtoul(html.c_str() + x_at, nullptr, 10);
  std::vector<std::vector<double>> out = data_columns("[" + script_texts(html, "chart-x").at(x_index) + "]");
  for (auto& y : data_columns(script_texts(html, "chart-data").at(k))) out.push_back(std::move(y));
  return out;
}

}  // namespace lever::test
