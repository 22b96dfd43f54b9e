// Named signals over time, read from a CSV file or taken from lever::Results, so that tests can
// look trajectories up by name whether they come from a reference file, the CLI or the library.
#pragma once
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <istream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/results.hpp"

namespace lever::test {

struct SignalTable {
  std::vector<std::string> names;            // column names; "time" first
  std::vector<std::vector<double>> columns;  // columns[k][row]

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  bool has(const std::string& name) const { return std::find(names.begin(), names.end(), name) != names.end(); }
  const std::vector<double>& time() const { return column("time"); }
  const std::vector<double>& column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::out_of_range("no signal '" + name + "' in the table");
    return columns[static_cast<std::size_t>(it - names.begin())];
  }
};

namespace detail {

// Header cells may be quoted ("time"); the files read here have no separators inside names.
inline std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) {
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = cell.substr(1, cell.size() - 2);
    cells.push_back(cell);
  }
  return cells;
}

}  // namespace detail

// CSV text with a header row and numeric rows, such as the MSL references or `lever simulate`
// output; `source` names it in errors.
inline SignalTable parse_signal_csv(std::istream& in, const std::string& source) {
  SignalTable table;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(source + " is empty");
  table.names = detail::split_cells(line);
  table.columns.resize(table.names.size());
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = detail::split_cells(line);
    if (cells.size() != table.names.size())
      throw std::runtime_error(source + ":" + std::to_string(line_number) + ": " + std::to_string(cells.size()) +
                               " cells, the header has " + std::to_string(table.names.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) table.columns[k].push_back(std::stod(cells[k]));
  }
  return table;
}

inline SignalTable parse_signal_csv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parse_signal_csv(in, source);
}

inline SignalTable read_signal_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  return parse_signal_csv(in, path);
}

inline SignalTable to_signal_table(const Results& results) {
  SignalTable table;
  table.names = {"time"};
  table.names.insert(table.names.end(), results.names.begin(), results.names.end());
  table.columns.assign(table.names.size(), {});
  table.columns[0] = results.time;
  for (std::size_t row = 0; row < results.rows(); ++row)
    for (std::size_t signal = 0; signal < results.signals(); ++signal)
      table.columns[signal + 1].push_back(results.at(row, signal));
  return table;
}

// y at time t by linear interpolation in (times, values); times non-decreasing and covering t.
inline double interpolate(const std::vector<double>& times, const std::vector<double>& values, double t) {
  if (times.empty() || t < times.front() || t > times.back())
    throw std::out_of_range("time " + std::to_string(t) + " is outside the simulated range");
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  if (upper == times.end()) return values.back();                          // t is the last time
  const std::size_t hi = static_cast<std::size_t>(upper - times.begin());  // >= 1: t >= times.front()
  const std::size_t lo = hi - 1;                                           // times[lo] <= t < times[hi]
  const double a = (t - times[lo]) / (times[hi] - times[lo]);
  return values[lo] + a * (values[hi] - values[lo]);
}

}  // namespace lever::test
