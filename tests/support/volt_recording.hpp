// A recording made by lever itself: the Volt simulated on the 300 s test cycle and written back as
// a recording CSV (time first, SI, no units in the header), so tests can conceal an effect in it.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"

namespace lever::test {

using RecordingRow = std::map<std::string, double>;  // by column name, SI

// Simulates `signals` (the Volt's variable names), lets `edit` change each row, and writes `time`
// plus the `recorded` columns (all of `signals` when empty). Repeated event rows are dropped: a
// recording's time must increase.
inline std::string make_volt_recording(const ScratchDirectory& dir, const std::string& name,
                                       const std::vector<std::string>& signals,
                                       const std::function<void(RecordingRow&)>& edit = {},
                                       std::vector<std::string> recorded = {}) {
  const std::string raw = dir.file("raw_" + name);
  const auto run = run_lever({"simulate", source_path("models/volt_ev.toml"), "--cycle",
                              source_path("tests/models/diagnose_cycle_300s.csv"), "--rtol", "1e-5", "--signals", signal_list(signals),
                              "-o", raw});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  if (recorded.empty()) recorded = signals;
  recorded.insert(recorded.begin(), "time");
  std::ifstream in(raw);
  std::string header, line, cell;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::stringstream s(header); std::getline(s, cell, ',');) names.push_back(cell);
  const std::string path = dir.file(name);
  std::ofstream out(path);
  for (std::size_t c = 0; c < recorded.size(); ++c) out << (c ? "," : "") << recorded[c];
  out << "\n";
  double last_time = -INFINITY;
  char buffer[32];
  while (std::getline(in, line)) {
    RecordingRow row;
    std::stringstream s(line);
    for (const std::string& n : names) std::getline(s, cell, ','), row[n] = std::stod(cell);
    if (row["time"] == last_time) continue;
    last_time = row["time"];
    if (edit) edit(row);
    for (std::size_t c = 0; c < recorded.size(); ++c) {
      std::snprintf(buffer, sizeof buffer, "%.17g", row[recorded[c]]);
      out << (c ? "," : "") << buffer;
    }
    out << "\n";
  }
  return path;
}

}  // namespace lever::test
