#include "apps/lever/plot_result_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "core/error.hpp"
#include "diagnose/recording.hpp"

namespace lever::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trimmed(std::string s) {
  s.erase(0, s.find_first_not_of(" \t"));
  s.erase(s.find_last_not_of(" \t") + 1);
  return s;
}

// "battery.v [V]" -> {"battery.v", "V"}; no brackets -> {text, ""} and false.
bool split_unit(const std::string& text, std::string& name, std::string& unit) {
  const std::size_t open = text.rfind('[');
  if (open == std::string::npos || text.back() != ']') {
    name = trimmed(text);
    unit.clear();
    return false;
  }
  name = trimmed(text.substr(0, open));
  unit = trimmed(text.substr(open + 1, text.size() - open - 2));
  return true;
}

void set_unit(SignalColumn& c, const std::string& unit, const std::string& where) {
  try {
    c.unit = parse_unit(unit);
  } catch (const InputError& e) {
    throw InputError(where + ": unit '" + unit + "' of '" + c.name + "': " + e.what());
  }
  c.unit_text = unit;
  c.unit_known = true;
}

// ---- CSV ----

SignalTable read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "'");
  SignalTable table;
  table.file = path;
  std::string line;
  int line_number = 0;
  if (!diagnose::table::read_header_line(in, line, line_number)) throw InputError(path + ": empty file, no header");
  const auto header = diagnose::table::split_cells(line, ',');
  std::string name, unit;
  Unit time_unit;
  const bool time_has_unit = split_unit(std::string(header[0]), name, unit);
  if (name != "time")
    throw InputError(path + ":" + std::to_string(line_number) + ": the first column is '" + std::string(header[0]) +
                     "', expected time");
  if (time_has_unit) time_unit = parse_unit(unit);
  for (std::size_t k = 1; k < header.size(); ++k) {
    SignalColumn& c = table.columns.emplace_back();
    if (split_unit(std::string(header[k]), c.name, unit))
      set_unit(c, unit, path + ":" + std::to_string(line_number));
    if (c.name.empty())
      throw InputError(path + ":" + std::to_string(line_number) + ": column " + std::to_string(k + 1) + " has no name");
  }
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = diagnose::table::split_cells(line, ',');
    if (cells.size() != header.size())
      throw InputError(path + ":" + std::to_string(line_number) + ": " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(header.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double v = kNaN;
      const std::string_view cell = cells[k];
      if (!cell.empty() && cell != "nan" && cell != "NaN") {
        const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (error != std::errc() || end != cell.data() + cell.size())
          throw InputError(path + ":" + std::to_string(line_number) + ": column " + std::to_string(k + 1) + " ('" +
                           std::string(header[k]) + "'): '" + std::string(cell) + "' is not a number");
      }
      if (k == 0) {
        if (!std::isfinite(v))
          throw InputError(path + ":" + std::to_string(line_number) + ": time is missing or not a number");
        table.time.push_back(v * time_unit.scale + time_unit.offset);
      } else {
        const SignalColumn& c = table.columns[k - 1];
        table.columns[k - 1].si.push_back(v * c.unit.scale + c.unit.offset);
      }
    }
  }
  if (table.time.empty()) throw InputError(path + ": a header but no rows");
  return table;
}

// ---- MAT v4 (Dymola's result layout, as solvers/results.cpp writes it) ----

struct Matrix {
  std::int32_t rows = 0, cols = 0;
  std::vector<double> values;  // column-major
  double at(std::int32_t r, std::int32_t c) const { return values[static_cast<std::size_t>(c) * rows + r]; }
};

template <typename T>
void read_elements(std::istream& in, std::size_t count, std::vector<double>& out) {
  std::vector<T> raw(count);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(count * sizeof(T)));
  out.assign(raw.begin(), raw.end());
}

std::map<std::string, Matrix> read_matrices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "'");
  std::map<std::string, Matrix> out;
  std::int32_t header[5];
  while (in.read(reinterpret_cast<char*>(header), sizeof header)) {
    const std::int32_t type = header[0], namlen = header[4];
    Matrix m{header[1], header[2], {}};
    if (type < 0 || type >= 1000 || header[3] != 0 || m.rows < 0 || m.cols < 0 || namlen <= 0 || namlen > 4096)
      throw InputError(path + ": not a little-endian MAT v4 file lever can read (matrix header " +
                       std::to_string(type) + ")");
    std::string name(static_cast<std::size_t>(namlen), '\0');
    in.read(name.data(), namlen);
    name.resize(std::strlen(name.c_str()));
    const std::size_t count = static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols);
    switch ((type / 10) % 10) {
      case 0: read_elements<double>(in, count, m.values); break;
      case 1: read_elements<float>(in, count, m.values); break;
      case 2: read_elements<std::int32_t>(in, count, m.values); break;
      case 3: read_elements<std::int16_t>(in, count, m.values); break;
      case 4: read_elements<std::uint16_t>(in, count, m.values); break;
      case 5: read_elements<std::uint8_t>(in, count, m.values); break;
      default: throw InputError(path + ": matrix '" + name + "' has an unknown element type");
    }
    if (!in) throw InputError(path + ": matrix '" + name + "' is cut short");
    out[name] = std::move(m);
  }
  return out;
}

const Matrix& matrix(const std::map<std::string, Matrix>& all, const std::string& name, const std::string& path) {
  const auto it = all.find(name);
  if (it == all.end()) throw InputError(path + ": no '" + name + "' matrix: not a result file lever wrote");
  return it->second;
}

// The k-th string of a text matrix: a column when transposed (binTrans), else a row.
std::string text_at(const Matrix& m, std::int32_t k, bool transposed) {
  std::string s;
  const std::int32_t length = transposed ? m.rows : m.cols;
  for (std::int32_t c = 0; c < length; ++c) {
    const char ch = static_cast<char>(transposed ? m.at(c, k) : m.at(k, c));
    if (ch == '\0') break;
    s += ch;
  }
  return trimmed(s);
}

SignalTable read_mat(const std::string& path) {
  const auto all = read_matrices(path);
  const Matrix& aclass = matrix(all, "Aclass", path);
  const bool transposed = aclass.rows >= 4 && text_at(aclass, 3, false) == "binTrans";
  const Matrix& names = matrix(all, "name", path);
  const Matrix& descriptions = matrix(all, "description", path);
  const Matrix& info = matrix(all, "dataInfo", path);
  const Matrix& data1 = matrix(all, "data_1", path);
  const Matrix& data2 = matrix(all, "data_2", path);
  const std::int32_t count = transposed ? names.cols : names.rows;
  const auto info_at = [&](std::int32_t var, std::int32_t field) {
    return static_cast<std::int32_t>(transposed ? info.at(field, var) : info.at(var, field));
  };
  const std::int32_t times = transposed ? data2.cols : data2.rows;
  const auto value = [&](const Matrix& m, std::int32_t column, std::int32_t t) {
    return transposed ? m.at(column, t) : m.at(t, column);
  };
  SignalTable table;
  table.file = path;
  for (std::int32_t t = 0; t < times; ++t) table.time.push_back(value(data2, 0, t));
  for (std::int32_t var = 1; var < count; ++var) {
    SignalColumn c;
    const std::string description = text_at(descriptions, var, transposed);
    std::string unit, ignored;
    c.name = text_at(names, var, transposed);
    if (split_unit(description, ignored, unit)) set_unit(c, unit, path);
    const std::int32_t which = info_at(var, 0), column = info_at(var, 1);
    const Matrix& source = which == 1 ? data1 : data2;
    const std::int32_t index = std::abs(column) - 1, sign = column < 0 ? -1 : 1;
    if ((which != 1 && which != 2) || index < 0 || index >= (transposed ? source.rows : source.cols))
      throw InputError(path + ": dataInfo of '" + c.name + "' points outside data_" + std::to_string(which));
    for (std::int32_t t = 0; t < times; ++t) c.si.push_back(sign * value(source, index, which == 1 ? 0 : t));
    table.columns.push_back(std::move(c));
  }
  return table;
}

}  // namespace

SignalTable read_signal_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".csv") return read_csv(path);
  if (ext == ".mat") return read_mat(path);
  throw InputError("'" + path + "': unknown result format '" + ext + "' (lever plot reads .csv and .mat)");
}

}  // namespace lever::cli
