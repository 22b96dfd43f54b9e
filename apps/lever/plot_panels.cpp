#include "apps/lever/plot_panels.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace lever::cli {
namespace {

std::string unit_key(const SignalColumn& c) { return c.unit_known ? c.unit_text : "?" + c.name; }

Curve curve_of(const SignalTable& table, const SignalColumn& c) {
  return Curve{c.name, table.time, c.shown(), is_reference_name(c.name)};
}

LineFigure figure_of(const SignalTable& table, const std::vector<std::size_t>& columns) {
  LineFigure f;
  std::string first_unit = unit_key(table.columns[columns[0]]);
  for (std::size_t k : columns) {
    const SignalColumn& c = table.columns[k];
    (unit_key(c) == first_unit ? f.left : f.right).push_back(curve_of(table, c));
  }
  const auto describe = [](const std::vector<Curve>& curves, const SignalColumn& c, std::string& label,
                           std::string& unit) {
    label = curves.size() == 1 ? c.name : "";
    unit = c.unit_known ? c.unit_text : "unit unknown";
  };
  describe(f.left, table.columns[columns[0]], f.y_label, f.y_unit);
  for (std::size_t k : columns)
    if (unit_key(table.columns[k]) != first_unit) {
      describe(f.right, table.columns[k], f.right_label, f.right_unit);
      break;
    }
  std::string names;
  for (const Curve& c : f.left) names += (names.empty() ? "" : ", ") + c.label;
  for (const Curve& c : f.right) names += (names.empty() ? "" : ", ") + c.label;
  f.title = names.size() > 90 ? names.substr(0, 87) + "..." : names;
  return f;
}

}  // namespace

bool is_reference_name(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  const std::string last = dot == std::string::npos ? name : name.substr(dot + 1);
  for (const char* word : {"target", "reference", "setpoint"})
    if (last.find(word) != std::string::npos) return true;
  return false;
}

std::vector<LineFigure> panels_by_unit(const SignalTable& table, const std::vector<std::size_t>& chosen) {
  std::vector<std::string> units;
  for (std::size_t k : chosen)
    if (std::find(units.begin(), units.end(), unit_key(table.columns[k])) == units.end())
      units.push_back(unit_key(table.columns[k]));
  std::vector<LineFigure> out;
  for (const std::string& unit : units) {
    std::vector<std::size_t> members;
    for (std::size_t k : chosen)
      if (unit_key(table.columns[k]) == unit) members.push_back(k);
    out.push_back(figure_of(table, members));
  }
  return out;
}

std::vector<LineFigure> panels_as_given(const SignalTable& table, const std::string& panels) {
  std::vector<LineFigure> out;
  std::size_t start = 0;
  while (start <= panels.size()) {
    std::size_t end = panels.find(';', start);
    if (end == std::string::npos) end = panels.size();
    const std::string group = panels.substr(start, end - start);
    start = end + 1;
    if (group.find_first_not_of(" ,") == std::string::npos) continue;
    const std::vector<std::size_t> members = select_signals(table, group, "--panels");
    std::vector<std::string> units;
    for (std::size_t k : members)
      if (std::find(units.begin(), units.end(), unit_key(table.columns[k])) == units.end())
        units.push_back(unit_key(table.columns[k]));
    if (units.size() > 2)
      throw InputError("--panels '" + group + "': " + std::to_string(units.size()) +
                       " units in one panel; a panel has a left and a right axis (split it with ';')");
    out.push_back(figure_of(table, members));
  }
  if (out.empty()) throw InputError("--panels '" + panels + "' names no signal");
  return out;
}

LineFigure against(const LineFigure& figure, const SignalColumn& x) {
  const std::vector<double> xs = x.shown();
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (std::isfinite(xs[k])) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
  LineFigure out = figure;
  out.x_label = x.name;
  out.x_unit = x.unit_known ? x.unit_text : "unit unknown";
  out.scatter = true;
  out.group = "x:" + x.name;
  out.bands.clear();
  std::vector<double> sorted_x;
  for (std::size_t k : order) sorted_x.push_back(xs[k]);
  for (auto* curves : {&out.left, &out.right})
    for (Curve& c : *curves) {
      std::vector<double> y;
      for (std::size_t k : order) y.push_back(k < c.y.size() ? c.y[k] : NAN);
      c.x = sorted_x;
      c.y = std::move(y);
    }
  return out;
}

}  // namespace lever::cli
