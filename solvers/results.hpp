// Simulation results: named signals sampled at output times, and their writers.
#pragma once
#include <string>
#include <vector>

namespace lever {

struct Results {
  std::vector<std::string> names;         // signal names, without "time"
  std::vector<std::string> descriptions;  // same length as names (may be empty strings)
  std::vector<double> time;               // output times, non-decreasing (events may repeat a time)
  std::vector<double> values;             // row-major: values[row * names.size() + signal]

  std::size_t rows() const { return time.size(); }
  std::size_t signals() const { return names.size(); }
  double at(std::size_t row, std::size_t signal) const { return values[row * names.size() + signal]; }
  void append_row(double t, const std::vector<double>& row);  // row.size() == names.size()
};

// CSV: header `time,name1,name2,...`, one row per output time, full double precision (%.17g).
void write_csv(const Results& results, const std::string& path);
// Modelica/Dymola result file (MAT v4: Aclass, name, description, dataInfo, data_1, data_2).
void write_mat(const Results& results, const std::string& path);
// Picks the writer from the extension (.csv or .mat); throws InputError for anything else.
void write_results(const Results& results, const std::string& path);

}  // namespace lever
