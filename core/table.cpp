// One-dimensional interpolation tables: validation, Akima-type node slopes, evaluation, CSV input.
#include "core/table.hpp"
#include "core/input_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace lever {
namespace {


void validate(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() && y.empty()) throw std::invalid_argument("Table1D: no points (x and y are empty)");
  if (x.size() != y.size()) {
    throw std::invalid_argument("Table1D: x has " + std::to_string(x.size()) + " values but y has " +
                                std::to_string(y.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) throw std::invalid_argument("Table1D: x[" + std::to_string(i) + "] is not finite");
    if (!std::isfinite(y[i])) throw std::invalid_argument("Table1D: y[" + std::to_string(i) + "] is not finite");
  }
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      throw std::invalid_argument("Table1D: x must be strictly increasing, but x[" + std::to_string(i) +
                                  "] = " + number_text(x[i]) + " is not greater than x[" +
                                  std::to_string(i - 1) + "] = " + number_text(x[i - 1]));
    }
  }
}

// How strongly the secants a and b disagree. Akima's weight is |a - b|; the |a + b| / 2 term is
// Moler's "makima" modification: it is zero only where both secants are flat, so a node next to a
// flat stretch takes the flat side's slope and flat stretches stay flat (no overshoot into them,
// which plain Akima gives where a flat side meets a straight sloped side).
double disagreement(double a, double b) { return std::abs(a - b) + 0.5 * std::abs(a + b); }

// Node derivatives for the cubic Hermite form. Each node's slope is the average of its two adjacent
// secants, each weighted by how much the secants on the *other* side disagree, so the slope follows
// the straighter side. Beyond the ends the end secants are taken to continue unchanged: the end
// nodes therefore take the end secant, and a step next to an end does not overshoot. Where all four
// secants are zero both weights vanish and the slope is the plain average (0). Needs >= 2 points.
std::vector<double> akima_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  std::vector<double> secants(x.size() - 1);
  for (std::ptrdiff_t k = 0; k + 1 < n; ++k) secants[k] = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
  const auto secant = [&](std::ptrdiff_t k) { return secants[std::clamp<std::ptrdiff_t>(k, 0, n - 2)]; };

  std::vector<double> slopes(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double left = secant(i - 1), right = secant(i);
    const double weight_of_left = disagreement(secant(i + 1), right);
    const double weight_of_right = disagreement(left, secant(i - 2));
    const double total = weight_of_left + weight_of_right;
    slopes[i] = total > 0.0 ? (weight_of_left * left + weight_of_right * right) / total : 0.5 * (left + right);
  }
  return slopes;
}

// Cubic Hermite piece from (x0, y0, slope d0) to (x1, y1, slope d1), written as
// y0 + d0 s + c2 s^2 + c3 s^3 with s = x - x0; returns the value or derivative of the given order.
double hermite(double x0, double x1, double y0, double y1, double d0, double d1, double x, int order) {
  const double h = x1 - x0, s = x - x0;
  const double secant = (y1 - y0) / h;
  const double c2 = (3.0 * secant - 2.0 * d0 - d1) / h;
  const double c3 = (d0 + d1 - 2.0 * secant) / (h * h);
  switch (order) {
    case 0: return y0 + s * (d0 + s * (c2 + s * c3));
    case 1: return d0 + s * (2.0 * c2 + 3.0 * c3 * s);
    default: return 2.0 * c2 + 6.0 * c3 * s;
  }
}

// Straight piece through (x0, y0) with the given slope.
double straight(double x0, double y0, double slope, double x, int order) {
  switch (order) {
    case 0: return y0 + slope * (x - x0);
    case 1: return slope;
    default: return 0.0;
  }
}

// ---- CSV reading ----

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t\r\n";
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  text = text.substr(first, text.find_last_not_of(blanks) - first + 1);
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') text = trim(text.substr(1, text.size() - 2));
  return text;
}

// Cells of one line, trimmed; plain ',' separation (no quoted commas).
void split_cells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  for (std::size_t start = 0;;) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

bool is_skipped_line(std::string_view line) {
  const auto content = trim(line);
  return content.empty() || content.front() == '#';
}

bool is_decimal_index(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string list_columns(const std::vector<std::string>& header) {
  std::string out;
  for (const auto& name : header) out += (out.empty() ? "'" : ", '") + name + "'";
  return out;
}

// A column by header name, or else by 0-based index written in decimal (a name wins over an index).
std::size_t find_column(const std::vector<std::string>& header, const std::string& wanted, const SourceLoc& where) {
  const auto by_name = std::find(header.begin(), header.end(), trim(wanted));
  if (by_name != header.end()) return static_cast<std::size_t>(by_name - header.begin());
  if (is_decimal_index(wanted)) {
    std::size_t index = 0;
    const auto result = std::from_chars(wanted.data(), wanted.data() + wanted.size(), index);
    if (result.ec == std::errc() && index < header.size()) return index;
  }
  throw InputError("column '" + wanted + "' not found; available columns (name or 0-based index): " +
                       list_columns(header),
                   where);
}

// A finite number filling the whole cell (a leading '+' is allowed), or throws naming the cell.
double parse_number(std::string_view cell, const std::string& column, const SourceLoc& where) {
  std::string_view digits = cell;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (result.ec != std::errc() || result.ptr != digits.data() + digits.size() || !std::isfinite(value)) {
    throw InputError("column '" + column + "': '" + std::string(cell) + "' is not a finite number", where);
  }
  return value;
}

}  // namespace

Table1D::Table1D(std::vector<double> x, std::vector<double> y, Interpolation interpolation,
                 Extrapolation extrapolation)
    : x_(std::move(x)), y_(std::move(y)), interpolation_(interpolation), extrapolation_(extrapolation) {
  validate(x_, y_);
  if (interpolation_ == Interpolation::Smooth && x_.size() >= 2) slope_ = akima_slopes(x_, y_);
}

std::size_t Table1D::segment(double x) const {
  const auto above = std::upper_bound(x_.begin(), x_.end(), x);
  const auto index = static_cast<std::size_t>(above - x_.begin());
  return std::clamp<std::size_t>(index, 1, x_.size() - 1) - 1;
}

double Table1D::evaluate(double x, int order) const {
  if (order < 0 || order > 2) {
    throw std::invalid_argument("Table1D::evaluate: derivative order " + std::to_string(order) +
                                " is not supported (0, 1 or 2)");
  }
  const std::size_t last = x_.size() - 1;
  if (last == 0) return order == 0 ? y_[0] : 0.0;

  const bool smooth = interpolation_ == Interpolation::Smooth;
  if (x < x_.front() || x > x_.back()) {
    const std::size_t end = x < x_.front() ? 0 : last;
    if (extrapolation_ == Extrapolation::Hold) return order == 0 ? y_[end] : 0.0;
    // The end slope of the interpolant, so that a Smooth table stays C1 across its ends.
    const std::size_t end_segment = end == 0 ? 0 : last - 1;
    const double end_slope =
        smooth ? slope_[end]
               : (y_[end_segment + 1] - y_[end_segment]) / (x_[end_segment + 1] - x_[end_segment]);
    return straight(x_[end], y_[end], end_slope, x, order);
  }

  const std::size_t i = segment(x);
  if (smooth) return hermite(x_[i], x_[i + 1], y_[i], y_[i + 1], slope_[i], slope_[i + 1], x, order);
  return straight(x_[i], y_[i], (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]), x, order);
}

Table1D Table1D::from_csv(const std::string& path, const std::string& x_column, const std::string& y_column,
                          Interpolation interpolation, Extrapolation extrapolation) {
  require_readable_file(path);
  std::ifstream file(path);
  if (!file) throw InputError("cannot open table file", SourceLoc{path, 0, 0});

  std::string line;
  int line_number = 0;
  std::vector<std::string_view> cells;
  std::vector<std::string> header;
  while (header.empty() && std::getline(file, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);  // UTF-8 byte order mark
    if (is_skipped_line(line)) continue;
    split_cells(line, cells);
    header.assign(cells.begin(), cells.end());
  }
  if (header.empty()) throw InputError("table file has no header row", SourceLoc{path, 0, 0});

  const SourceLoc header_loc{path, line_number, 0};
  const std::size_t x_index = find_column(header, x_column, header_loc);
  const std::size_t y_index = find_column(header, y_column, header_loc);
  const std::string& x_name = header[x_index];
  const std::string& y_name = header[y_index];

  std::vector<double> x, y;
  int previous_line = 0;
  int ended_at = 0;  // the first line where a chosen column is empty: the shorter column's end
  while (std::getline(file, line)) {
    ++line_number;
    if (is_skipped_line(line)) continue;
    split_cells(line, cells);
    const auto cell = [&](std::size_t index) { return index < cells.size() ? cells[index] : std::string_view{}; };
    const SourceLoc here{path, line_number, 0};
    if (cell(x_index).empty() || cell(y_index).empty()) {
      if (ended_at == 0) ended_at = line_number;
      continue;
    }
    // A column may end before the file does (tables of different lengths side by side), but an
    // empty cell with values after it is a hole in the data, not something to interpolate over.
    if (ended_at != 0)
      throw InputError("columns '" + x_name + "' and '" + y_name + "': an empty cell, but values follow it on line " +
                           std::to_string(line_number) + "; fill it in or end the column here",
                       SourceLoc{path, ended_at, 0});

    const double x_value = parse_number(cell(x_index), x_name, here);
    const double y_value = parse_number(cell(y_index), y_name, here);
    if (!x.empty() && !(x_value > x.back())) {
      throw InputError("column '" + x_name + "': x must be strictly increasing, but " + number_text(x_value) +
                           " is not greater than " + number_text(x.back()) + " on line " +
                           std::to_string(previous_line),
                       here);
    }
    x.push_back(x_value);
    y.push_back(y_value);
    previous_line = line_number;
  }
  if (x.size() < 2) {
    throw InputError("table needs at least 2 data rows with values in columns '" + x_name + "' and '" + y_name +
                         "', found " + std::to_string(x.size()),
                     SourceLoc{path, 0, 0});
  }
  return Table1D(std::move(x), std::move(y), interpolation, extrapolation);
}

}  // namespace lever
