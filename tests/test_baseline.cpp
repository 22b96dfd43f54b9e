// The baseline of `lever diagnose`: a recording that lever made itself from models/volt_ev.toml
// on a 60 s cycle, fed back, must match to rounding; with battery.i scaled by 1.05 the energy
// error is +5 % by construction and the current's RMSE is 5 % of its RMS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "diagnose/baseline.hpp"
#include "support/run_lever.hpp"

namespace {

using lever::test::ScratchDirectory;
using lever::test::source_path;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Table read_csv(const std::string& path) {
  Table t;
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  for (std::stringstream s(line); std::getline(s, cell, ',');) t.header.push_back(cell);
  while (std::getline(in, line)) {
    auto& row = t.rows.emplace_back();
    for (std::stringstream s(line); std::getline(s, cell, ',');) row.push_back(std::stod(cell));
  }
  return t;
}

// A header rewrite: "name [unit]" and the conversion from SI into that unit.
struct Rename {
  std::string header;
  std::function<double(double)> from_si;
};

// Simulates the Volt on the 60 s cycle with lever itself, then writes the recording with headers
// in other units (body.v in km/h, battery.T in C); `edit` may change a row (SI values, by name).
std::string make_recording(const ScratchDirectory& dir, const std::string& name,
                           const std::function<void(std::map<std::string, double>&)>& edit = {}) {
  const std::string raw = dir.file("raw_" + name);
  const auto run = lever::test::run_lever({"simulate", source_path("models/volt_ev.toml"), "--cycle",
                                           source_path("tests/models/diagnose_cycle_60s.csv"), "--rtol", "1e-5", "--signals",
                                           "cycle.v_target,body.v,battery.v,battery.i,battery.T", "-o", raw});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const Table t = read_csv(raw);
  const std::map<std::string, Rename> renames{
      {"body.v", {"body.v [km/h]", [](double v) { return v * 3.6; }}},
      {"battery.T", {"battery.T [C]", [](double T) { return T - 273.15; }}},
      {"battery.v", {"battery.v [V]", [](double v) { return v; }}},
  };
  const std::string path = dir.file(name);
  std::ofstream out(path);
  for (std::size_t c = 0; c < t.header.size(); ++c)
    out << (c ? "," : "") << (renames.count(t.header[c]) ? renames.at(t.header[c]).header : t.header[c]);
  out << "\n";
  char buffer[32];
  for (const auto& row : t.rows) {
    std::map<std::string, double> named;
    for (std::size_t c = 0; c < row.size(); ++c) named[t.header[c]] = row[c];
    if (edit) edit(named);
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      const double si = named[t.header[c]];
      if (std::isnan(si)) {
        out << ",";  // a missing sample
        continue;
      }
      std::snprintf(buffer, sizeof buffer, "%.17g", renames.count(t.header[c]) ? renames.at(t.header[c]).from_si(si) : si);
      out << (c ? "," : "") << buffer;
    }
    out << "\n";
  }
  return path;
}

const lever::diagnose::SignalBaseline& signal(const lever::diagnose::Baseline& b, const std::string& name) {
  for (const auto& s : b.signals)
    if (s.name == name) return s;
  ADD_FAILURE() << "no signal " << name;
  return b.signals.front();
}

// The model starts from the recording's pack temperature (a line through its first 10 s, 1e-4 K
// off the exact start here), which moves the solver's steps and event instants: what is left is
// the simulation's own tolerance, not a mismatch.
constexpr double kSolverNrmse = 2e-3;
constexpr double kSolverEnergyPct = 0.2;

TEST(Baseline, ItsOwnRecordingFedBackMatchesToTheSolverTolerance) {
  const ScratchDirectory dir;
  const auto b = lever::diagnose::run_baseline(source_path("models/volt_ev.toml"), make_recording(dir, "self.csv"));
  EXPECT_EQ(b.driven, (std::vector<std::string>{"cycle.v_target"}));
  ASSERT_EQ(b.signals.size(), 4u);  // body.v, battery.v, battery.i, battery.T: the drive is no measurement
  for (const auto& s : b.signals) {
    EXPECT_EQ(s.figures.samples, 61u) << s.name;
    if (s.name != "battery.T") {
      EXPECT_LT(s.figures.nrmse, kSolverNrmse) << s.name;
    }
  }
  EXPECT_LT(signal(b, "battery.T").figures.rmse, 1e-3);  // [K]; its range here is 0.01 K
  ASSERT_TRUE(b.battery_energy_error_pct.has_value());
  EXPECT_GT(b.model_energy, 1e4);  // the pack delivers energy on this cycle: the ratio means something
  EXPECT_LT(std::abs(*b.battery_energy_error_pct), kSolverEnergyPct);
}

TEST(Baseline, MissingSamplesAreSkipped) {
  const ScratchDirectory dir;
  int row = 0;
  const auto blank_some = [&](std::map<std::string, double>& r) {
    if (row++ % 3 == 1) r["battery.v"] = NAN;
  };
  const auto b = lever::diagnose::run_baseline(source_path("models/volt_ev.toml"), make_recording(dir, "gaps.csv", blank_some));
  EXPECT_EQ(signal(b, "battery.v").figures.samples, 41u);  // rows 1, 4, ..., 58 blanked: 20 of 61
  EXPECT_LT(signal(b, "battery.v").figures.nrmse, kSolverNrmse);
  EXPECT_LT(std::abs(*b.battery_energy_error_pct), kSolverEnergyPct);
}

TEST(Baseline, CurrentScaledByFivePercentGivesPlusFivePercentEnergy) {
  const ScratchDirectory dir;
  double sum_i2 = 0.0;
  int n = 0;
  const auto scale = [&](std::map<std::string, double>& r) {
    sum_i2 += r["battery.i"] * r["battery.i"];
    ++n;
    r["battery.i"] *= 1.05;
  };
  const auto b = lever::diagnose::run_baseline(source_path("models/volt_ev.toml"), make_recording(dir, "scaled.csv", scale));
  ASSERT_TRUE(b.battery_energy_error_pct.has_value());
  EXPECT_NEAR(*b.battery_energy_error_pct, 5.0, 1.05 * kSolverEnergyPct);  // (1.05 E - E) / E
  const auto& i = signal(b, "battery.i").figures;
  EXPECT_GT(i.nrmse, 0.0);
  // The error is 0.05*i at every sample, so the RMSE is 5 % of the model current's RMS.
  EXPECT_NEAR(i.rmse, 0.05 * std::sqrt(sum_i2 / n), 0.02 * 0.05 * std::sqrt(sum_i2 / n));
  EXPECT_LT(signal(b, "battery.v").figures.nrmse, kSolverNrmse);  // only the current was changed
}

TEST(Baseline, CommandLineWritesTheReport) {
  const ScratchDirectory dir;
  const std::string recording = make_recording(dir, "cli.csv");
  const auto run = lever::test::run_lever(
      {"diagnose", source_path("models/volt_ev.toml"), "--recording", recording, "--report", dir.file("report")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("battery.i"), std::string::npos) << run.out;
  const std::string json = lever::test::read_file(dir.file("report/diagnosis.json"));
  // keyed by the recording's path as given (two trip.csv in two folders stay two)
  for (const std::string& part : {std::string("\"baseline\""), "\"" + recording + "\"", std::string("\"signals\""),
                                  std::string("\"body.v\": {\"rmse\": "), std::string("\"battery_energy_error_pct\": ")})
    EXPECT_NE(json.find(part), std::string::npos) << part << " in\n" << json;
  // the drive is no measurement: listed among the recording's drives, never as a signal compared
  EXPECT_EQ(json.substr(0, json.find("\"recordings\"")).find("cycle.v_target"), std::string::npos);
}

}  // namespace
