// Two-dimensional tables: validation, bilinear evaluation with its partial derivatives, grid CSV input.
#include "core/table2d.hpp"
#include "core/input_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace lever {
namespace {


void validate_breakpoints(const std::vector<double>& u, const char* name) {
  if (u.empty()) throw std::invalid_argument(std::string("Table2D: ") + name + " has no breakpoints");
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (!std::isfinite(u[i]))
      throw std::invalid_argument(std::string("Table2D: ") + name + "[" + std::to_string(i) + "] is not finite");
    if (i > 0 && !(u[i] > u[i - 1])) {
      throw std::invalid_argument(std::string("Table2D: ") + name + " must be strictly increasing, but " + name +
                                  "[" + std::to_string(i) + "] = " + number_text(u[i]) + " is not greater than " +
                                  name + "[" + std::to_string(i - 1) + "] = " + number_text(u[i - 1]));
    }
  }
}

// Row-major copy of z, checked to be len(u1) rows of len(u2) finite values.
std::vector<double> flatten_grid(const std::vector<std::vector<double>>& z, std::size_t rows, std::size_t columns) {
  if (z.size() != rows) {
    throw std::invalid_argument("Table2D: z has " + std::to_string(z.size()) + " rows but u1 has " +
                                std::to_string(rows) + " breakpoints");
  }
  std::vector<double> flat;
  flat.reserve(rows * columns);
  for (std::size_t i = 0; i < rows; ++i) {
    if (z[i].size() != columns) {
      throw std::invalid_argument("Table2D: row " + std::to_string(i) + " of z has " + std::to_string(z[i].size()) +
                                  " values but u2 has " + std::to_string(columns) + " breakpoints");
    }
    for (std::size_t j = 0; j < columns; ++j) {
      if (!std::isfinite(z[i][j]))
        throw std::invalid_argument("Table2D: z[" + std::to_string(i) + "][" + std::to_string(j) + "] is not finite");
      flat.push_back(z[i][j]);
    }
  }
  return flat;
}

// Where u falls along one axis: the cell's end nodes, the weight of the upper node (the local
// coordinate, 0 at lo and 1 at hi, beyond [0, 1] when extrapolating linearly) and its derivative
// with respect to u (0 where Hold clamps u, and along an axis of a single breakpoint).
struct AxisPosition {
  std::size_t lo = 0, hi = 0;
  double weight = 0.0, weight_slope = 0.0;
};

AxisPosition locate(const std::vector<double>& breaks, double u, Extrapolation extrapolation) {
  if (breaks.size() == 1) return {};
  const bool clamped = extrapolation == Extrapolation::Hold && (u < breaks.front() || u > breaks.back());
  if (clamped) u = std::clamp(u, breaks.front(), breaks.back());
  // Same cell choice as Table1D: a breakpoint belongs to the cell on its right, the last to the last cell.
  const auto above = static_cast<std::size_t>(std::upper_bound(breaks.begin(), breaks.end(), u) - breaks.begin());
  const std::size_t lo = std::clamp<std::size_t>(above, 1, breaks.size() - 1) - 1;
  const double width = breaks[lo + 1] - breaks[lo];
  return {lo, lo + 1, (u - breaks[lo]) / width, clamped ? 0.0 : 1.0 / width};
}

// ---- grid CSV reading ----

struct Cell {
  std::string_view text;  // trimmed
  int column = 0;         // 1-based character column of the cell's first character
};

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t\r\n";
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(blanks) - first + 1);
}

// ',' separated cells; trailing empty cells (a trailing comma from a spreadsheet) are dropped.
std::vector<Cell> split_cells(std::string_view line) {
  std::vector<Cell> cells;
  for (std::size_t start = 0;;) {
    const auto comma = line.find(',', start);
    const std::string_view raw = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const std::string_view text = trim(raw);
    const auto offset = text.empty() ? start : static_cast<std::size_t>(text.data() - line.data());
    cells.push_back({text, static_cast<int>(offset) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  while (!cells.empty() && cells.back().text.empty()) cells.pop_back();
  return cells;
}

bool is_skipped_line(std::string_view line) {
  const auto content = trim(line);
  return content.empty() || content.front() == '#';
}

double parse_cell(const Cell& cell, const char* what, const std::string& path, int line) {
  std::string_view digits = cell.text;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || result.ec != std::errc() || result.ptr != digits.data() + digits.size() || !std::isfinite(value)) {
    const std::string shown = cell.text.empty() ? "an empty cell" : "'" + std::string(cell.text) + "'";
    throw InputError(std::string(what) + ": " + shown + " is not a finite number", SourceLoc{path, line, cell.column});
  }
  return value;
}

}  // namespace

Table2D::Table2D(std::vector<double> u1, std::vector<double> u2, std::vector<std::vector<double>> z,
                 Extrapolation extrapolation)
    : u1_(std::move(u1)), u2_(std::move(u2)), extrapolation_(extrapolation) {
  validate_breakpoints(u1_, "u1");
  validate_breakpoints(u2_, "u2");
  z_ = flatten_grid(z, u1_.size(), u2_.size());
}

double Table2D::evaluate(double u1, double u2, int partial) const {
  if (partial < 0 || partial > (kByU1 | kByU2)) {
    throw std::invalid_argument("Table2D::evaluate: partial derivative " + std::to_string(partial) +
                                " is not one of 0 (value), 1 (d/du1), 2 (d/du2), 3 (d2/du1du2)");
  }
  const AxisPosition row = locate(u1_, u1, extrapolation_);
  const AxisPosition col = locate(u2_, u2, extrapolation_);
  const double z00 = z(row.lo, col.lo), z10 = z(row.hi, col.lo);
  const double z01 = z(row.lo, col.hi), z11 = z(row.hi, col.hi);
  const double s = row.weight, t = col.weight;
  switch (partial) {
    case 0: {
      const double low = z00 + s * (z10 - z00), high = z01 + s * (z11 - z01);  // along u1 at both u2 edges
      return low + t * (high - low);
    }
    case kByU1: return row.weight_slope * ((1.0 - t) * (z10 - z00) + t * (z11 - z01));
    case kByU2: return col.weight_slope * ((1.0 - s) * (z01 - z00) + s * (z11 - z10));
    default: return row.weight_slope * col.weight_slope * (z11 - z10 - z01 + z00);
  }
}

Table2D Table2D::from_grid_csv(const std::string& path, Extrapolation extrapolation) {
  require_readable_file(path);
  std::ifstream file(path);
  if (!file) throw InputError("cannot open grid table file", SourceLoc{path, 0, 0});

  std::string line;
  int line_number = 0;
  int header_line = 0;
  std::size_t width = 0;  // cells per row: the corner (or u1) cell and one per u2 breakpoint
  std::vector<double> u1, u2;
  std::vector<std::vector<double>> z;
  int previous_row_line = 0;
  while (std::getline(file, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);  // UTF-8 byte order mark
    if (is_skipped_line(line)) continue;
    const std::vector<Cell> cells = split_cells(line);
    const SourceLoc here{path, line_number, 0};

    if (header_line == 0) {  // corner cell (free text), then the u2 breakpoints
      header_line = line_number;
      width = cells.size();
      if (width < 2)
        throw InputError("the first row of a grid table needs a corner cell followed by the u2 breakpoints", here);
      for (std::size_t j = 1; j < width; ++j) {
        const double value = parse_cell(cells[j], "u2 breakpoint", path, line_number);
        if (!u2.empty() && !(value > u2.back())) {
          throw InputError("u2 breakpoints must be strictly increasing, but " + number_text(value) +
                               " is not greater than " + number_text(u2.back()),
                           SourceLoc{path, line_number, cells[j].column});
        }
        u2.push_back(value);
      }
      continue;
    }

    if (cells.size() != width) {
      throw InputError("row has " + std::to_string(cells.size()) + " cells but the first row (line " +
                           std::to_string(header_line) + ") has " + std::to_string(width) +
                           ": a u1 breakpoint and one value per u2 breakpoint",
                       here);
    }
    const double row_key = parse_cell(cells[0], "u1 breakpoint", path, line_number);
    if (!u1.empty() && !(row_key > u1.back())) {
      throw InputError("u1 breakpoints must be strictly increasing, but " + number_text(row_key) +
                           " is not greater than " + number_text(u1.back()) + " on line " +
                           std::to_string(previous_row_line),
                       SourceLoc{path, line_number, cells[0].column});
    }
    std::vector<double> values;
    values.reserve(width - 1);
    for (std::size_t j = 1; j < width; ++j) values.push_back(parse_cell(cells[j], "table value", path, line_number));
    u1.push_back(row_key);
    z.push_back(std::move(values));
    previous_row_line = line_number;
  }
  if (header_line == 0) throw InputError("grid table file has no rows (only comments or blank lines)", SourceLoc{path, 0, 0});
  if (u1.empty()) throw InputError("grid table has no data rows after its first row", SourceLoc{path, header_line, 0});
  return Table2D(std::move(u1), std::move(u2), std::move(z), extrapolation);
}

}  // namespace lever
