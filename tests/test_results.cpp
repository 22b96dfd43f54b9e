// Result writers, checked with readers that do not share code with them: a small CSV parser, the MAT
// v4 layout walked by hand from the spec, and libmatio.
#include <gtest/gtest.h>
#include <matio.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "solvers/results.hpp"

namespace fs = std::filesystem;

namespace {

// A fresh, empty directory per test, removed afterwards.
class ResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("lever_results_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string file(const std::string& name) const { return (directory_ / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(directory_)) found.push_back(entry.path().filename());
    return found;
  }

  fs::path directory_;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

// Two signals, with values that only survive a text round trip at full precision.
lever::Results tricky_results() {
  lever::Results results;
  results.names = {"v,out", "say \"hi\""};
  results.descriptions = {"Voltage [V]", ""};
  results.append_row(0.0, {0.1, -0.0});
  results.append_row(1.0 / 3.0, {5e-324, 1.7976931348623157e308});
  results.append_row(1.0 / 3.0, {-2.2250738585072014e-308, std::acos(-1.0)});
  results.append_row(2.5, {123456789012345678.0, -1e-300});
  return results;
}

// ---- an independent CSV reader (RFC 4180 fields, '\n' line ends) ----

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  const std::string text = read_text(path);
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "the last line must end with a newline";
  EXPECT_EQ(text.find('\r'), std::string::npos) << "line ends must be '\\n'";
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(split_csv_line(line));
  return lines;
}

double parse_double(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: '" << text << "'";
  return value;
}

// ---- MAT v4 walked by hand: each matrix is 5 int32, the name with its NUL, then the data ----

struct RawMatrix {
  std::int32_t type, mrows, ncols, imagf;
  std::string name;
};

std::vector<RawMatrix> raw_matrices(const std::string& path) {
  const std::string bytes = read_text(path);
  std::vector<RawMatrix> matrices;
  std::size_t at = 0;
  while (at < bytes.size()) {
    std::int32_t header[5];
    if (at + sizeof header > bytes.size()) throw std::runtime_error("truncated header");
    std::memcpy(header, bytes.data() + at, sizeof header);
    at += sizeof header;
    const std::string name(bytes.data() + at);  // stops at the NUL
    if (name.size() + 1 != static_cast<std::size_t>(header[4])) throw std::runtime_error("bad namlen");
    at += header[4];
    const int precision = header[0] / 10 % 10;
    const std::size_t element = precision == 0 ? 8 : precision == 2 ? 4 : precision == 5 ? 1 : 0;
    if (element == 0) throw std::runtime_error("unexpected precision in type " + std::to_string(header[0]));
    at += element * static_cast<std::size_t>(header[1]) * static_cast<std::size_t>(header[2]);
    matrices.push_back({header[0], header[1], header[2], header[3], name});
  }
  if (at != bytes.size()) throw std::runtime_error("trailing bytes");
  return matrices;
}

// ---- libmatio ----

struct MatFile {
  explicit MatFile(const std::string& path) : handle(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {}
  ~MatFile() {
    if (handle) Mat_Close(handle);
  }
  mat_t* handle;
};

using MatVariable = std::unique_ptr<matvar_t, decltype(&Mat_VarFree)>;

MatVariable read_variable(const MatFile& mat, const char* name) {
  MatVariable variable(Mat_VarRead(mat.handle, name), &Mat_VarFree);
  if (!variable) throw std::runtime_error(std::string("matio cannot read ") + name);
  return variable;
}

// The strings stored as the columns of a char matrix, trailing NUL/space padding removed.
std::vector<std::string> text_columns(const matvar_t& variable) {
  EXPECT_EQ(variable.class_type, MAT_C_CHAR);
  const auto* chars = static_cast<const char*>(variable.data);
  std::vector<std::string> columns;
  for (std::size_t column = 0; column < variable.dims[1]; ++column) {
    std::string text(chars + column * variable.dims[0], variable.dims[0]);
    text.erase(text.find_last_not_of(std::string(" \0", 2)) + 1);
    columns.push_back(text);
  }
  return columns;
}

// The rows of a char matrix, exactly as stored (padding kept).
std::vector<std::string> text_rows(const matvar_t& variable) {
  EXPECT_EQ(variable.class_type, MAT_C_CHAR);
  const auto* chars = static_cast<const char*>(variable.data);
  std::vector<std::string> rows(variable.dims[0]);
  for (std::size_t column = 0; column < variable.dims[1]; ++column) {
    for (std::size_t row = 0; row < variable.dims[0]; ++row) rows[row] += chars[column * variable.dims[0] + row];
  }
  return rows;
}

// Element (row, column) of a numeric matrix, which matio hands back as doubles.
double number(const matvar_t& variable, std::size_t row, std::size_t column) {
  EXPECT_EQ(variable.class_type, MAT_C_DOUBLE);
  return static_cast<const double*>(variable.data)[column * variable.dims[0] + row];
}

// ---- Results ----

TEST(Results, AppendRowStoresRowMajor) {
  lever::Results results;
  results.names = {"a", "b"};
  results.append_row(0.0, {1.0, 2.0});
  results.append_row(0.5, {3.0, 4.0});
  EXPECT_EQ(results.rows(), 2u);
  EXPECT_EQ(results.time, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(results.at(1, 0), 3.0);
  EXPECT_EQ(results.at(0, 1), 2.0);
}

TEST(Results, AppendRowRejectsWrongSize) {
  lever::Results results;
  results.names = {"a", "b"};
  EXPECT_THROW(results.append_row(0.0, {1.0}), std::invalid_argument);
  EXPECT_THROW(results.append_row(0.0, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_EQ(results.rows(), 0u);
  EXPECT_TRUE(results.values.empty());
}

// ---- CSV ----

TEST_F(ResultsTest, CsvRoundTripsEveryBit) {
  const lever::Results results = tricky_results();
  lever::write_csv(results, file("out.csv"));
  const auto lines = read_csv(file("out.csv"));

  ASSERT_EQ(lines.size(), 1 + results.rows());
  EXPECT_EQ(lines[0], (std::vector<std::string>{"time", "v,out", "say \"hi\""}));
  for (std::size_t row = 0; row < results.rows(); ++row) {
    ASSERT_EQ(lines[row + 1].size(), 3u) << "row " << row;
    EXPECT_EQ(bits(parse_double(lines[row + 1][0])), bits(results.time[row])) << "time of row " << row;
    for (std::size_t signal = 0; signal < 2; ++signal) {
      EXPECT_EQ(bits(parse_double(lines[row + 1][signal + 1])), bits(results.at(row, signal)))
          << "row " << row << " signal " << signal << ": '" << lines[row + 1][signal + 1] << "'";
    }
  }
}

TEST_F(ResultsTest, CsvQuotesOnlyNamesThatNeedIt) {
  lever::Results results;
  results.names = {"R1.i", "a,b", "q\"x"};
  results.descriptions = {"", "", ""};
  lever::write_csv(results, file("names.csv"));
  EXPECT_EQ(read_text(file("names.csv")), "time,R1.i,\"a,b\",\"q\"\"x\"\n");
}

TEST_F(ResultsTest, CsvRejectsInconsistentValues) {
  lever::Results results;
  results.names = {"a"};
  results.time = {0.0, 1.0};
  results.values = {1.0};
  EXPECT_THROW(lever::write_csv(results, file("bad.csv")), std::invalid_argument);
  EXPECT_TRUE(entries().empty());
}

// ---- MAT ----

TEST_F(ResultsTest, MatHasTheDymolaMatricesInOrderWithTheirTypes) {
  lever::write_mat(tricky_results(), file("out.mat"));
  const auto matrices = raw_matrices(file("out.mat"));
  // 51 = uint8 text, 20 = int32, 0 = double (all little-endian), as OpenModelica's reader demands.
  const std::vector<std::pair<std::string, std::int32_t>> expected = {
      {"Aclass", 51}, {"name", 51}, {"description", 51}, {"dataInfo", 20}, {"data_1", 0}, {"data_2", 0}};
  ASSERT_EQ(matrices.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(matrices[i].name, expected[i].first);
    EXPECT_EQ(matrices[i].type, expected[i].second) << matrices[i].name;
    EXPECT_EQ(matrices[i].imagf, 0) << matrices[i].name;
  }
}

TEST_F(ResultsTest, MatReadBackWithMatio) {
  const lever::Results results = tricky_results();
  lever::write_mat(results, file("out.mat"));
  const MatFile mat(file("out.mat"));
  ASSERT_NE(mat.handle, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat.handle), MAT_FT_MAT4);

  const auto aclass = read_variable(mat, "Aclass");
  EXPECT_EQ(text_rows(*aclass),
            (std::vector<std::string>{"Atrajectory", "1.1        ", "           ", "binTrans   "}));

  const auto names = read_variable(mat, "name");
  EXPECT_EQ(text_columns(*names), (std::vector<std::string>{"time", "v,out", "say \"hi\""}));
  const auto descriptions = read_variable(mat, "description");
  EXPECT_EQ(text_columns(*descriptions), (std::vector<std::string>{"Time in [s]", "Voltage [V]", ""}));

  const auto data_info = read_variable(mat, "dataInfo");
  ASSERT_EQ(data_info->dims[0], 4u);
  ASSERT_EQ(data_info->dims[1], 3u);
  const double time_info[4] = {0, 1, 0, -1};  // the abscissa, column 1, linear, undefined outside
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(number(*data_info, k, 0), time_info[k]) << "entry " << k;
  for (std::size_t signal = 1; signal < 3; ++signal) {
    EXPECT_EQ(number(*data_info, 0, signal), 2.0) << "signal " << signal << " lives in data_2";
    EXPECT_EQ(number(*data_info, 1, signal), signal + 1.0) << "signal " << signal << " column";
    EXPECT_EQ(number(*data_info, 2, signal), 0.0);
    EXPECT_EQ(number(*data_info, 3, signal), -1.0);
  }

  const auto data_1 = read_variable(mat, "data_1");
  ASSERT_EQ(data_1->dims[0], 1u);
  ASSERT_EQ(data_1->dims[1], 2u);
  EXPECT_EQ(number(*data_1, 0, 0), 0.0);
  EXPECT_EQ(number(*data_1, 0, 1), 2.5);

  // Follow dataInfo like a plotting tool would: the signal's column of data_2 holds its values.
  const auto data_2 = read_variable(mat, "data_2");
  ASSERT_EQ(data_2->dims[0], 3u);
  ASSERT_EQ(data_2->dims[1], results.rows());
  for (std::size_t row = 0; row < results.rows(); ++row) {
    EXPECT_EQ(bits(number(*data_2, 0, row)), bits(results.time[row])) << "time of row " << row;
    for (std::size_t signal = 0; signal < 2; ++signal) {
      const auto column = static_cast<std::size_t>(number(*data_info, 1, signal + 1)) - 1;
      EXPECT_EQ(bits(number(*data_2, column, row)), bits(results.at(row, signal)))
          << "row " << row << " signal " << signal;
    }
  }
}

TEST_F(ResultsTest, MatWithoutRowsIsStillReadable) {
  lever::Results results;
  results.names = {"x"};
  results.descriptions = {"position"};
  lever::write_mat(results, file("empty.mat"));
  const MatFile mat(file("empty.mat"));
  ASSERT_NE(mat.handle, nullptr);
  EXPECT_EQ(text_columns(*read_variable(mat, "name")), (std::vector<std::string>{"time", "x"}));
  const auto data_2 = read_variable(mat, "data_2");
  EXPECT_EQ(data_2->dims[0], 2u);
  EXPECT_EQ(data_2->dims[1], 0u);
}

TEST_F(ResultsTest, MatRejectsMissingDescriptions) {
  lever::Results results;
  results.names = {"a", "b"};
  results.descriptions = {"only one"};
  EXPECT_THROW(lever::write_mat(results, file("bad.mat")), std::invalid_argument);
  EXPECT_TRUE(entries().empty());
}

// ---- choosing the format ----

TEST_F(ResultsTest, WriteResultsPicksTheFormatFromTheExtension) {
  const lever::Results results = tricky_results();
  lever::write_results(results, file("upper.CSV"));
  EXPECT_EQ(read_text(file("upper.CSV")).rfind("time,", 0), 0u);
  lever::write_results(results, file("mixed.Mat"));
  EXPECT_EQ(raw_matrices(file("mixed.Mat")).front().name, "Aclass");
}

TEST_F(ResultsTest, WriteResultsRejectsUnknownFormats) {
  const lever::Results results = tricky_results();
  try {
    lever::write_results(results, file("out.xyz"));
    FAIL() << "expected InputError";
  } catch (const lever::InputError& error) {
    EXPECT_STREQ(error.what(), "unknown output format '.xyz' (use .csv or .mat)");
  }
  try {
    lever::write_results(results, file("noextension"));
    FAIL() << "expected InputError";
  } catch (const lever::InputError& error) {
    EXPECT_NE(std::string(error.what()).find(file("noextension")), std::string::npos) << error.what();
  }
  EXPECT_TRUE(entries().empty());
}

// ---- atomic writes ----

TEST_F(ResultsTest, AtomicWriteReplacesTheFile) {
  write_text(file("data.txt"), "old contents");
  lever::write_file_atomically(file("data.txt"), [](std::ostream& out) { out << "new"; });
  EXPECT_EQ(read_text(file("data.txt")), "new");
  EXPECT_EQ(entries(), (std::vector<std::string>{"data.txt"}));
}

TEST_F(ResultsTest, AtomicWriteWhoseWriterThrowsLeavesNothingBehind) {
  const auto failing = [](std::ostream& out) {
    out << "half of it";
    throw std::runtime_error("writer failed");
  };
  EXPECT_THROW(lever::write_file_atomically(file("fresh.txt"), failing), std::runtime_error);
  EXPECT_TRUE(entries().empty()) << "neither the file nor a temporary may remain";

  write_text(file("kept.txt"), "old contents");
  EXPECT_THROW(lever::write_file_atomically(file("kept.txt"), failing), std::runtime_error);
  EXPECT_EQ(read_text(file("kept.txt")), "old contents");
  EXPECT_EQ(entries(), (std::vector<std::string>{"kept.txt"}));
}

TEST_F(ResultsTest, AtomicWriteWithAFailedStreamKeepsTheOldFile) {
  write_text(file("kept.txt"), "old contents");
  const auto broken = [](std::ostream& out) {
    out << "partial";
    out.setstate(std::ios::badbit);  // what a failed write(2) leaves behind
  };
  try {
    lever::write_file_atomically(file("kept.txt"), broken);
    FAIL() << "expected InputError";
  } catch (const lever::InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("cannot write '" + file("kept.txt") + "': ", 0), 0u) << error.what();
  }
  EXPECT_EQ(read_text(file("kept.txt")), "old contents");
  EXPECT_EQ(entries(), (std::vector<std::string>{"kept.txt"}));
}

TEST_F(ResultsTest, AtomicWriteIntoMissingDirectoryNamesThePath) {
  const std::string path = file("missing/out.csv");
  try {
    lever::write_file_atomically(path, [](std::ostream& out) { out << "x"; });
    FAIL() << "expected InputError";
  } catch (const lever::InputError& error) {
    EXPECT_EQ(std::string(error.what()), "cannot write '" + path + "': No such file or directory");
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(ResultsTest, AtomicWriteOntoADirectoryFailsAtRenameAndCleansUp) {
  fs::create_directory(file("taken"));
  try {
    lever::write_file_atomically(file("taken"), [](std::ostream& out) { out << "x"; });
    FAIL() << "expected InputError";
  } catch (const lever::InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("cannot write '" + file("taken") + "': ", 0), 0u) << error.what();
  }
  EXPECT_TRUE(fs::is_directory(file("taken")));
  EXPECT_EQ(entries(), (std::vector<std::string>{"taken"}));
}

TEST_F(ResultsTest, ResultWritersIntoMissingDirectoryNameThePath) {
  for (const std::string name : {"missing/out.csv", "missing/out.mat"}) {
    try {
      lever::write_results(tricky_results(), file(name));
      FAIL() << "expected InputError for " << name;
    } catch (const lever::InputError& error) {
      EXPECT_NE(std::string(error.what()).find("'" + file(name) + "'"), std::string::npos) << error.what();
    }
  }
  EXPECT_TRUE(entries().empty());
}

}  // namespace
