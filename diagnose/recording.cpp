#include "diagnose/recording.hpp"
#include "core/input_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "core/error.hpp"
#include "core/name_list.hpp"
#include "core/number_text.hpp"
#include "core/close_names.hpp"

namespace lever::diagnose {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxRecordingTime = 1e9;  // s

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool skipped(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

bool is_nan_text(std::string_view s) {
  return s.size() == 3 && std::tolower(s[0]) == 'n' && std::tolower(s[1]) == 'a' && std::tolower(s[2]) == 'n';
}

// "column 'battery.i'", with the log's header when a map named it.
std::string column_label(const Recording& rec, const RecordingColumn& column) {
  std::string label = "column '" + column.name + "'";
  if (const auto mapped = rec.mapped_from.find(column.name); mapped != rec.mapped_from.end())
    label += " (log column '" + mapped->second.log_column + "')";
  return label;
}

// "battery.v [V]" -> name and unit text; no brackets: the unit is SI, left empty.
RecordingColumn parse_header(std::string_view cell, const SourceLoc& where) {
  RecordingColumn column;
  column.header_column = where.column;
  const std::size_t open = cell.find('[');
  if (open == std::string_view::npos) {
    column.name = std::string(cell);
  } else {
    if (cell.back() != ']')
      throw InputError("column header '" + std::string(cell) + "': a unit is written 'name [unit]'", where);
    column.name = std::string(trim(cell.substr(0, open)));
    column.unit_text = std::string(trim(cell.substr(open + 1, cell.size() - open - 2)));
    try {
      column.unit = parse_unit(column.unit_text);
    } catch (const InputError& e) {
      throw InputError("column '" + column.name + "': bad unit '" + column.unit_text + "': " + e.what(), where);
    }
  }
  if (column.name.empty()) throw InputError("a column header has no name", where);
  return column;
}

double parse_cell(std::string_view text, const std::string& label, const SourceLoc& where) {
  if (text.empty() || is_nan_text(text)) return kMissing;
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw InputError(label + ": '" + std::string(text) + "' is not a number", where);
  return value;
}

// One row's cell for `conversion`, in SI (NaN when missing or past the row's end).
double read_cell(const std::vector<std::string_view>& cells, const table::CellConversion& conversion,
                 const std::string& path, int line_number) {
  const std::string_view text = conversion.cell < cells.size() ? cells[conversion.cell] : std::string_view{};
  const SourceLoc where{path, line_number, int(conversion.cell + 1)};
  return parse_cell(text, conversion.label, where) * conversion.scale + conversion.offset;
}

}  // namespace

namespace table {

std::vector<std::string_view> split_cells(std::string_view line, char separator) {
  std::vector<std::string_view> cells;
  for (std::size_t start = 0;;) {
    const std::size_t end = line.find(separator, start);
    cells.push_back(trim(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) return cells;
    start = end + 1;
  }
}

bool read_header_line(std::istream& in, std::string& line, int& line_number) {
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);  // UTF-8 byte order mark
    if (!skipped(line)) return true;
  }
  return false;
}

CellConversion convert_cell(std::string label, std::size_t cell, const Unit& unit, double log_scale, double log_offset) {
  return CellConversion{std::move(label), cell, log_scale * unit.scale, log_offset * unit.scale + unit.offset};
}

void read_rows(std::istream& in, int line_number, const RowLayout& layout, Recording& rec) {
  const std::string& path = rec.file;
  const std::string& time_label = layout.time.label;
  std::string line;
  int previous_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (skipped(line)) continue;
    const std::vector<std::string_view> cells = split_cells(line, layout.separator);
    if (cells.size() > layout.header_cells)
      throw InputError("row has " + std::to_string(cells.size()) + " cells but the header has " +
                           std::to_string(layout.header_cells),
                       SourceLoc{path, line_number, int(layout.header_cells + 1)});
    const SourceLoc time_loc{path, line_number, int(layout.time.cell + 1)};
    const double t = read_cell(cells, layout.time, path, line_number);
    if (std::isnan(t)) throw InputError(time_label + ": the time is missing", time_loc);
    // A recording's times become a run's output grid: a jump to 1e300 s is a broken file.
    if (std::abs(t) > kMaxRecordingTime)
      throw InputError(time_label + ": the time " + number_text(t) + " s is beyond " + number_text(kMaxRecordingTime) +
                           " s (about 30 years)",
                       time_loc);
    if (!rec.time.empty() && !(t > rec.time.back()))
      throw InputError(time_label + ": time must be strictly increasing, but " + number_text(t) +
                           (t == rec.time.back() ? " repeats" : " is less than") + " the time " +
                           number_text(rec.time.back()) + " on line " + std::to_string(previous_line),
                       time_loc);
    rec.time.push_back(t);
    previous_line = line_number;
    const auto read_into = [&](std::vector<RecordingColumn>& columns, const std::vector<CellConversion>& conversions) {
      for (std::size_t c = 0; c < columns.size(); ++c)
        columns[c].values.push_back(read_cell(cells, conversions[c], path, line_number));
    };
    read_into(rec.columns, layout.columns);
    read_into(rec.context, layout.context);
  }
  if (rec.time.size() < 2)
    throw InputError("the recording needs at least 2 rows, found " + std::to_string(rec.time.size()),
                     SourceLoc{path, line_number, 0});
  // A column of nothing but empty cells and nan compares with nothing: an rmse of nan, not a finding.
  for (const RecordingColumn& column : rec.columns)
    if (std::none_of(column.values.begin(), column.values.end(), [](double v) { return std::isfinite(v); }))
      throw InputError(column_label(rec, column) + " has no value in any row (every cell is empty or nan)",
                       SourceLoc{path, rec.header_line, column.header_column});
}

}  // namespace table

const RecordingColumn* Recording::find(const std::string& name) const {
  for (const RecordingColumn& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

const RecordingColumn* Recording::find_context(const std::string& name) const {
  for (const RecordingColumn& c : context)
    if (c.name == name) return &c;
  return nullptr;
}

Recording read_recording(const std::string& path) {
  require_readable_file(path);
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the recording", SourceLoc{path, 0, 0});
  Recording rec;
  rec.file = path;

  std::string line;
  int line_number = 0;
  if (!table::read_header_line(in, line, line_number))
    throw InputError("the recording has no header row", SourceLoc{path, 0, 0});
  rec.header_line = line_number;
  const std::vector<std::string_view> cells = table::split_cells(line, ',');

  const RecordingColumn time = parse_header(cells[0], SourceLoc{path, line_number, 1});
  if (time.name != "time")
    throw InputError("the first column must be 'time' [s], found '" + std::string(cells[0]) + "'",
                     SourceLoc{path, line_number, 1});
  if (!time.unit_text.empty() && !(time.unit.dim == parse_unit("s").dim))
    throw InputError("column 'time': unit '" + time.unit_text + "' is not a time", SourceLoc{path, line_number, 1});
  table::RowLayout layout;
  layout.header_cells = cells.size();
  layout.time = table::convert_cell("column 'time'", 0, time.unit);
  std::set<std::string> seen;
  for (std::size_t c = 1; c < cells.size(); ++c) {
    const SourceLoc where{path, line_number, int(c + 1)};
    rec.columns.push_back(parse_header(cells[c], where));
    if (!seen.insert(rec.columns.back().name).second)
      throw InputError("column '" + rec.columns.back().name + "' appears twice", where);
    layout.columns.push_back(
        table::convert_cell("column '" + rec.columns.back().name + "'", c, rec.columns.back().unit));
  }
  table::read_rows(in, line_number, layout, rec);
  return rec;
}

void check_against_model(const Recording& rec, const FlatSystem& system, const std::vector<VarId>& observable) {
  std::vector<std::string> names;
  for (VarId v : observable) names.push_back(system.variables[v].name);
  for (const RecordingColumn& column : rec.columns) {
    const auto mapped = rec.mapped_from.find(column.name);
    const SourceLoc where = mapped == rec.mapped_from.end() ? SourceLoc{rec.file, rec.header_line, column.header_column}
                                                             : mapped->second.map_entry;
    const std::string label = column_label(rec, column);
    const VarId v = system.find(column.name);
    if (v == kNoVar || std::find(observable.begin(), observable.end(), v) == observable.end()) {
      const std::vector<std::string> close = close_names(column.name, names);
      throw InputError(label + " names no variable of the model" +
                           (close.empty() ? std::string() : "; close names: " + name_list(close)),
                       where);
    }
    const std::string& declared = system.variables[v].unit;
    if (declared.empty() || column.unit_text.empty()) continue;  // no unit to compare, or SI as written
    const Dimension want = parse_unit(declared).dim;
    if (!(column.unit.dim == want))
      throw InputError(label + ": unit '" + column.unit_text + "' (" + column.unit.dim.to_string() +
                           ") does not fit the variable's unit " + declared + " (" + want.to_string() + ")",
                       where);
  }
}

}  // namespace lever::diagnose
