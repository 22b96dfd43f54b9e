#include "solvers/results.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace lever {

void Results::append_row(double t, const std::vector<double>& row) {
  if (row.size() != names.size()) {
    throw std::invalid_argument("Results::append_row: row has " + std::to_string(row.size()) +
                                " values but there are " + std::to_string(names.size()) + " signals");
  }
  time.push_back(t);
  values.insert(values.end(), row.begin(), row.end());
}

namespace {

void check_values_shape(const Results& results) {
  if (results.values.size() != results.rows() * results.signals()) {
    throw std::invalid_argument("Results: " + std::to_string(results.values.size()) + " values for " +
                                std::to_string(results.rows()) + " rows of " +
                                std::to_string(results.signals()) + " signals");
  }
}

void check_descriptions_shape(const Results& results) {
  if (results.descriptions.size() != results.names.size()) {
    throw std::invalid_argument("Results: " + std::to_string(results.descriptions.size()) +
                                " descriptions for " + std::to_string(results.names.size()) + " names");
  }
}

// ---- CSV ----

// RFC 4180: a field with a separator, quote or line break is quoted, inner quotes doubled.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

// Same text as printf("%.17g"), which round-trips every double, but independent of the C locale.
void write_number(std::ostream& out, double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17).ptr;
  out.write(buffer, end - buffer);
}

void write_csv_to(const Results& results, std::ostream& out) {
  out << "time";
  for (const std::string& name : results.names) out << ',' << csv_field(name);
  out << '\n';
  for (std::size_t row = 0; row < results.rows(); ++row) {
    write_number(out, results.time[row]);
    for (std::size_t signal = 0; signal < results.signals(); ++signal) {
      out << ',';
      write_number(out, results.at(row, signal));
    }
    out << '\n';
  }
}

// ---- MAT version 4 ----
// Each matrix: five int32 (type, mrows, ncols, imagf, namlen), the NUL-terminated name, then the
// elements column-major. type = 1000*M + 100*O + 10*P + T with M = 0 (little-endian), O = 0,
// P the element type and T = 0 numeric or 1 text.

static_assert(std::endian::native == std::endian::little, "MAT v4 files are written little-endian");

constexpr std::int32_t kDoubleMatrix = 0;  // P = 0 double, T = 0 numeric
constexpr std::int32_t kInt32Matrix = 20;  // P = 2 int32,  T = 0 numeric
constexpr std::int32_t kTextMatrix = 51;   // P = 5 uint8,  T = 1 text

template <typename T>
void write_raw(std::ostream& out, const T* data, std::size_t count) {
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(count * sizeof(T)));
}

std::int32_t mat_dimension(std::size_t size, const std::string& matrix) {
  if (size > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::length_error("MAT v4 matrix '" + matrix + "' has a dimension of " + std::to_string(size) +
                            ", more than int32 can hold");
  }
  return static_cast<std::int32_t>(size);
}

void write_matrix_header(std::ostream& out, std::int32_t type, std::size_t mrows, std::size_t ncols,
                         const std::string& name) {
  const std::int32_t header[5] = {type, mat_dimension(mrows, name), mat_dimension(ncols, name), 0,
                                  mat_dimension(name.size() + 1, name)};
  write_raw(out, header, 5);
  write_raw(out, name.c_str(), name.size() + 1);
}

std::size_t longest(const std::vector<std::string>& texts) {
  std::size_t length = 0;
  for (const std::string& text : texts) length = std::max(length, text.size());
  return length;
}

// A text matrix whose rows are `lines`, padded with spaces (the Aclass layout).
void write_text_rows(std::ostream& out, const std::string& name, const std::vector<std::string>& lines) {
  const std::size_t width = longest(lines);
  write_matrix_header(out, kTextMatrix, lines.size(), width, name);
  for (std::size_t column = 0; column < width; ++column) {
    for (const std::string& line : lines) out.put(column < line.size() ? line[column] : ' ');
  }
}

// A text matrix whose columns are `texts`, padded with NUL (the binTrans layout of name/description).
void write_text_columns(std::ostream& out, const std::string& name, const std::vector<std::string>& texts) {
  const std::size_t length = longest(texts);
  write_matrix_header(out, kTextMatrix, length, texts.size(), name);
  for (const std::string& text : texts) {
    out << text;
    for (std::size_t pad = text.size(); pad < length; ++pad) out.put('\0');
  }
}

// Per signal: data matrix (0 = the abscissa shared by all, 2 = data_2), column in it (1-based, time
// is column 1), interpolation (0 = linear), extrapolation (-1 = undefined outside the time range).
void write_data_info(std::ostream& out, std::size_t signals) {
  write_matrix_header(out, kInt32Matrix, 4, signals + 1, "dataInfo");
  const std::int32_t time_info[4] = {0, 1, 0, -1};
  write_raw(out, time_info, 4);
  for (std::size_t signal = 0; signal < signals; ++signal) {
    // Fits in int32: the header above already checked signals + 1.
    const std::int32_t info[4] = {2, static_cast<std::int32_t>(signal + 2), 0, -1};
    write_raw(out, info, 4);
  }
}

// data_1 holds the constant signals at the first and last time; we keep none there, so it is only
// time itself. Readers accept an empty data_1 for results without rows.
void write_data_1(std::ostream& out, const Results& results) {
  if (results.rows() == 0) {
    write_matrix_header(out, kDoubleMatrix, 0, 0, "data_1");
    return;
  }
  write_matrix_header(out, kDoubleMatrix, 1, 2, "data_1");
  const double span[2] = {results.time.front(), results.time.back()};
  write_raw(out, span, 2);
}

// data_2, transposed: one column per output time holding [time; signals...].
void write_data_2(std::ostream& out, const Results& results) {
  write_matrix_header(out, kDoubleMatrix, results.signals() + 1, results.rows(), "data_2");
  for (std::size_t row = 0; row < results.rows(); ++row) {
    write_raw(out, &results.time[row], 1);
    write_raw(out, results.values.data() + row * results.signals(), results.signals());
  }
}

void write_mat_to(const Results& results, std::ostream& out) {
  std::vector<std::string> names = {"time"};
  names.insert(names.end(), results.names.begin(), results.names.end());
  std::vector<std::string> descriptions = {"Time in [s]"};
  descriptions.insert(descriptions.end(), results.descriptions.begin(), results.descriptions.end());

  write_text_rows(out, "Aclass", {"Atrajectory", "1.1", "", "binTrans"});
  write_text_columns(out, "name", names);
  write_text_columns(out, "description", descriptions);
  write_data_info(out, results.signals());
  write_data_1(out, results);
  write_data_2(out, results);
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

}  // namespace

void write_csv(const Results& results, const std::string& path) {
  check_values_shape(results);
  write_file_atomically(path, [&](std::ostream& out) { write_csv_to(results, out); });
}

void write_mat(const Results& results, const std::string& path) {
  check_values_shape(results);
  check_descriptions_shape(results);
  write_file_atomically(path, [&](std::ostream& out) { write_mat_to(results, out); });
}

void write_results(const Results& results, const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (lowercase(extension) == ".csv") return write_csv(results, path);
  if (lowercase(extension) == ".mat") return write_mat(results, path);
  // Standard output and devices (/dev/null, a pipe) take CSV whatever their name.
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (path == "-" || (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
                      !std::filesystem::is_directory(status)))
    return write_csv(results, path);
  if (extension.empty()) throw InputError("output file '" + path + "' has no extension (use .csv or .mat)");
  throw InputError("unknown output format '" + extension + "' (use .csv or .mat)");
}

}  // namespace lever
