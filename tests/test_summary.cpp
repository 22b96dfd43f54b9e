// A netlist's [summary] against closed-form answers, its errors, --summary-json and --cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <fstream>

#include "support/run_lever.hpp"

namespace lever {
namespace {

using test::read_file;
using test::run_lever;
using test::ScratchDirectory;
using test::test_model;

// The value of entry `name` in --summary-json output (NaN when absent): the first "name": NUMBER
// (the "units" map, which repeats the names with strings, comes last).
double json_value(const std::string& json, const std::string& name) {
  const std::string key = "\"" + name + "\": ";
  for (std::size_t at = json.find(key); at != std::string::npos; at = json.find(key, at + 1)) {
    const char* start = json.c_str() + at + key.size();
    char* end = nullptr;
    const double value = std::strtod(start, &end);
    if (end != start) return value;
  }
  return std::nan("");
}

// Runs `lever simulate` with --summary-json and returns the JSON.
std::string summary_of(std::vector<std::string> arguments) {
  const ScratchDirectory dir;
  arguments.insert(arguments.begin(), "simulate");
  arguments.insert(arguments.end(), {"-o", dir.file("run.csv"), "--summary-json", dir.file("summary.json")});
  const test::CliRun run = run_lever(arguments);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return read_file(dir.file("summary.json"));
}

// RC discharge, V0 = 1000 V, tau = 1 s, T = 3 s.
constexpr double kV0 = 1000.0, kT = 3.0;
const double kHeat = kV0 * kV0 / 2 * (1 - std::exp(-2 * kT));  // J

TEST(Summary, IntegralOfAPowerIsTheHeatInJoulesOrMegajoules) {
  const std::string json = summary_of({test_model("summary_rc.toml")});
  EXPECT_NEAR(json_value(json, "heat"), kHeat / 1e6, 1e-6 * kHeat / 1e6);
  EXPECT_NEAR(json_value(json, "heat_si"), kHeat, 1e-6 * kHeat);
  EXPECT_NE(json.find("\"heat_si\": 498"), std::string::npos) << json;
  const std::string units = json.substr(json.find("\"units\""));
  EXPECT_NE(units.find("\"heat\": \"MJ\""), std::string::npos) << json;
  EXPECT_NE(units.find("\"heat_si\": \"J\""), std::string::npos) << "an integral of W is reported in J: " << json;
}

TEST(Summary, InitialAndFinalOfAnRcDischarge) {
  const std::string json = summary_of({test_model("summary_rc.toml")});
  EXPECT_NEAR(json_value(json, "v_start"), kV0 / 1000.0, 1e-12);  // kV
  EXPECT_NEAR(json_value(json, "v_end"), kV0 * std::exp(-kT), 1e-5 * kV0 * std::exp(-kT));
}

TEST(Summary, JsonNamesTheModelAndStopTime) {
  const std::string json = summary_of({test_model("summary_rc.toml"), "--stop-time", "2"});
  EXPECT_NE(json.find("\"model\": \"SummaryRc\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"stop_time\": 2,"), std::string::npos) << json;
  const double heat = kV0 * kV0 / 2 * (1 - std::exp(-4.0));
  EXPECT_NEAR(json_value(json, "heat_si"), heat, 1e-6 * heat);
}

TEST(Summary, ShareOfAPulseRmsOfASineAndARampsArea) {
  const std::string json = summary_of({test_model("summary_signals.toml")});
  EXPECT_NEAR(json_value(json, "ramp_area"), 0.5 * 4 * 2 + 2 * 5, 1e-6);
  // A dotted name nests: "grouped": { "ramp_area_again": ... }.
  const std::size_t group = json.find("\"grouped\": {");
  ASSERT_NE(group, std::string::npos) << json;
  EXPECT_NEAR(json_value(json.substr(group), "ramp_area_again"), 0.5 * 4 * 2 + 2 * 5, 1e-6);
  EXPECT_NEAR(json_value(json, "pulse_high"), 25.0, 1e-6);  // percent
  EXPECT_NEAR(json_value(json, "pulse_fraction"), 0.25, 1e-8);
  EXPECT_NEAR(json_value(json, "late"), 0.25, 1e-8);  // time >= 7.5 s of 10 s
  EXPECT_NEAR(json_value(json, "second_period"), 20.0, 1e-6);
  EXPECT_NEAR(json_value(json, "sine_rms"), 3.0 / std::sqrt(2.0), 1e-6);
}

TEST(Summary, MaxAbsIsTakenOnTheOutputGrid) {
  // The sine's peaks fall between the 0.4 s output times: the sampled maximum is below 3.
  double sampled = 0.0;
  for (int k = 0; k * 0.4 <= 10.0 + 1e-9; ++k) sampled = std::max(sampled, std::abs(3.0 * std::sin(M_PI * k * 0.4)));
  const std::string json = summary_of({test_model("summary_signals.toml")});
  EXPECT_LT(sampled, 2.9);
  EXPECT_NEAR(json_value(json, "sine_peak"), sampled, 1e-9);
  // On a grid through the peaks the maximum is the amplitude.
  EXPECT_NEAR(json_value(summary_of({test_model("summary_signals.toml"), "--interval", "0.5"}), "sine_peak"), 3.0, 1e-9);
}

TEST(Summary, VariablesAreResultsAndAStateForIntegrals) {
  const auto model = load_model(test_model("summary_rc.toml"));
  const VarId heat = model->system.find("summary.heat_si");
  ASSERT_NE(heat, kNoVar);
  EXPECT_TRUE(model->system.variables[heat].fixed);
  EXPECT_NE(model->system.variables[heat].derivative, kNoVar) << "integrated by the solver";
  EXPECT_EQ(model->system.variables[heat].unit, "J");
  const Results r = test::simulate_netlist(test_model("summary_rc.toml"));
  const auto column = std::find(r.names.begin(), r.names.end(), "summary.heat_si") - r.names.begin();
  ASSERT_LT(static_cast<std::size_t>(column), r.signals());
  EXPECT_EQ(r.at(0, column), 0.0);
  EXPECT_NEAR(r.at(r.rows() - 1, column), kHeat, 1e-6 * kHeat);
}

TEST(Summary, TableGoesToStdoutWithAFileAndToStderrWithCsv) {
  const ScratchDirectory dir;
  const test::CliRun to_file = run_lever({"simulate", test_model("summary_rc.toml"), "-o", dir.file("r.csv")});
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  EXPECT_NE(to_file.out.find("heat "), std::string::npos) << to_file.out;
  EXPECT_NE(to_file.out.find(" MJ  heat in the resistor\n"), std::string::npos) << to_file.out;
  const test::CliRun to_stdout = run_lever({"simulate", test_model("summary_rc.toml"), "--signals", "capacitor.v"});
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out.rfind("time,capacitor.v\n", 0), 0u) << "only the signals asked for: " << to_stdout.out.substr(0, 80);
  EXPECT_EQ(to_stdout.out.find("summary."), std::string::npos);
  EXPECT_NE(to_stdout.err.find("v_end "), std::string::npos) << to_stdout.err;
}

TEST(Summary, WithoutASummaryTheJsonHasOnlyTheRun) {
  const ScratchDirectory dir;
  const test::CliRun run = run_lever({"simulate", test_model("rc_discharge.toml"), "-o", dir.file("r.csv"),
                                      "--summary-json", dir.file("s.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");
  // The provenance fields first (docs/output-schemas.md), then the run's own: nothing else.
  const std::string json = read_file(dir.file("s.json"));
  EXPECT_EQ(json.rfind("{\n  \"schema\": \"lever.summary/1\",", 0), 0u) << json;
  const std::string run_fields = "\n  \"model\": \"RcDischarge\",\n  \"stop_time\": 3\n}\n";
  EXPECT_EQ(json.substr(json.size() - run_fields.size()), run_fields) << json;
  EXPECT_EQ(json.find("\"units\""), std::string::npos) << json;
}

// --- bad input ---

// An RC netlist ending in [summary] with `summary_lines`; the first of them is on line kFirstLine.
constexpr const char* kRcNetlist =
    "[settings]\nstop_time = 1.0\n\n"
    "[components.capacitor]\ntype = \"Capacitor\"\nv = { start = 1.0, fixed = true }\n\n"
    "[components.resistor]\ntype = \"Resistor\"\n\n"
    "[components.ground]\ntype = \"Ground\"\n\n"
    "[connections]\ntop = [\"capacitor.p\", \"resistor.p\"]\n"
    "bottom = [\"capacitor.n\", \"resistor.n\", \"ground.p\"]\n\n"
    "[summary]\n";
const int kFirstLine = static_cast<int>(std::count(kRcNetlist, kRcNetlist + std::strlen(kRcNetlist), '\n')) + 1;

std::string rc_with_summary(const ScratchDirectory& dir, const std::string& summary_lines) {
  const std::string path = dir.file("summary.toml");
  std::ofstream(path) << kRcNetlist << summary_lines;
  return path;
}

InputError load_error(const std::string& path) {
  try {
    load_model(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError("");
}

TEST(SummaryErrors, TheNetlistOfTheseTestsIsFine) {
  const ScratchDirectory dir;
  EXPECT_EQ(kFirstLine, 19);
  EXPECT_NO_THROW(load_model(rc_with_summary(dir, "v = { final = \"capacitor.v\", unit = \"mV\" }\n")));
}

TEST(SummaryErrors, TwoKindsInOneEntry) {
  const ScratchDirectory dir;
  const std::string path =
      rc_with_summary(dir, "fine = { final = \"capacitor.v\" }\nboth = { integral = \"resistor.i\", rms = \"resistor.i\" }\n");
  const InputError e = load_error(path);
  EXPECT_EQ(e.where().file, path);
  EXPECT_EQ(e.where().line, kFirstLine + 1);
  EXPECT_NE(std::string(e.what()).find("summary entry 'both' needs exactly one of"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("integral and rms"), std::string::npos) << e.what();
}

TEST(SummaryErrors, NoKindAtAll) {
  const ScratchDirectory dir;
  const InputError e = load_error(rc_with_summary(dir, "nothing = { unit = \"J\" }\n"));
  EXPECT_EQ(e.where().line, kFirstLine);
  EXPECT_NE(std::string(e.what()).find("(it has none)"), std::string::npos) << e.what();
}

TEST(SummaryErrors, UnknownKey) {
  const ScratchDirectory dir;
  const InputError e = load_error(rc_with_summary(dir, "x = { integral = \"resistor.i\", units = \"J\" }\n"));
  EXPECT_EQ(e.where().line, kFirstLine);
  EXPECT_NE(std::string(e.what()).find("unknown key 'units'"), std::string::npos) << e.what();
}

TEST(SummaryErrors, UnknownVariableNamesTheEntryLineAndColumn) {
  const ScratchDirectory dir;
  const std::string path = rc_with_summary(dir, "ok = { final = \"capacitor.v\" }\nloss = { integral = \"resistor.v*resistor.ii\" }\n");
  const InputError e = load_error(path);
  EXPECT_EQ(e.where().file, path);
  EXPECT_EQ(e.where().line, kFirstLine + 1);
  // `loss = { integral = ` is 20 characters: the quote at column 21, resistor.ii 12 further.
  EXPECT_EQ(e.where().column, 33);
  EXPECT_NE(std::string(e.what()).find("summary entry 'loss'"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("unknown variable 'resistor.ii'"), std::string::npos) << e.what();
}

TEST(SummaryErrors, UnitOfTheWrongDimension) {
  const ScratchDirectory dir;
  const std::string path = rc_with_summary(dir, "heat = { integral = \"resistor.v*resistor.i\", unit = \"kW\" }\n");
  const InputError e = load_error(path);
  EXPECT_EQ(e.where().line, kFirstLine);
  EXPECT_NE(std::string(e.what()).find("unit mismatch: 'kW'"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("kg*m^2/s^2"), std::string::npos) << "names the energy dimension: " << e.what();
}

TEST(SummaryErrors, AShareIsDimensionless) {
  const ScratchDirectory dir;
  const InputError e = load_error(rc_with_summary(dir, "on = { share = \"capacitor.v > 0.5\", unit = \"s\" }\n"));
  EXPECT_NE(std::string(e.what()).find("unit mismatch: 's'"), std::string::npos) << e.what();
  EXPECT_NO_THROW(load_model(rc_with_summary(dir, "on = { share = \"capacitor.v > 0.5\", unit = \"%\" }\n")));
}

TEST(SummaryErrors, UnknownUnitIsLocatedInTheUnit) {
  const ScratchDirectory dir;
  const InputError e = load_error(rc_with_summary(dir, "v = { final = \"capacitor.v\", unit = \"kVV\" }\n"));
  EXPECT_EQ(e.where().line, kFirstLine);
  EXPECT_NE(std::string(e.what()).find("unknown unit"), std::string::npos) << e.what();
}

TEST(SummaryErrors, CommandLineExitsWithTwo) {
  const ScratchDirectory dir;
  const std::string path = rc_with_summary(dir, "loss = { integral = \"resistor.ii\" }\n");
  const test::CliRun run = run_lever({"simulate", path});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(path + ":" + std::to_string(kFirstLine) + ":"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("summary entry 'loss'"), std::string::npos) << run.err;
}

// --- --cycle ---

TEST(Cycle, FileSetsTheDriveCycleAndTheStopTime) {
  // The trapezoid: 0 -> 5 m/s over 10 s, 10 s at 5 m/s, down over 10 s: 100 m in 30 s.
  const std::string json = summary_of({test_model("summary_cycle.toml"), "--cycle", test_model("summary_cycle_trapezoid.csv")});
  EXPECT_NE(json.find("\"stop_time\": 30,"), std::string::npos) << json;
  EXPECT_NEAR(json_value(json, "distance"), 0.1, 1e-7);  // km
}

TEST(Cycle, StopTimeGivenWins) {
  // 25 m up to 10 s, then 5 m/s for 2 s.
  const std::string json =
      summary_of({test_model("summary_cycle.toml"), "--cycle", test_model("summary_cycle_trapezoid.csv"), "--stop-time", "12"});
  EXPECT_NE(json.find("\"stop_time\": 12,"), std::string::npos) << json;
  EXPECT_NEAR(json_value(json, "distance"), 0.035, 1e-7);
}

TEST(Cycle, WithoutCycleTheNetlistsOwnFileIsUsed) {
  const std::string json = summary_of({test_model("summary_cycle.toml")});  // 2 m/s for 5 s
  EXPECT_NEAR(json_value(json, "distance"), 0.010, 1e-8);
}

TEST(Cycle, StandardNameIsBesideTheNetlist) {
  // tests/models has no cycles/ folder: the message shows where udds was looked for.
  const test::CliRun run = run_lever({"simulate", test_model("summary_cycle.toml"), "--cycle", "udds"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(test::source_path("tests/models/cycles/udds.csv")), std::string::npos) << run.err;
}

TEST(Cycle, UnreadableFileIsNamed) {
  const test::CliRun run = run_lever({"simulate", test_model("summary_cycle.toml"), "--cycle", "/nonexistent/cycle.csv"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent/cycle.csv"), std::string::npos) << run.err;
}

TEST(Cycle, NetlistWithoutDriveCycle) {
  const test::CliRun run =
      run_lever({"simulate", test_model("summary_rc.toml"), "--cycle", test_model("summary_cycle_trapezoid.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no DriveCycle"), std::string::npos) << run.err;
}

TEST(Cycle, NetlistWithTwoDriveCycles) {
  const ScratchDirectory dir;
  const std::string path = dir.file("two.toml");
  std::ofstream(path) << "[components.a]\ntype = \"DriveCycle\"\nfile = \"x.csv\"\n"
                         "[components.b]\ntype = \"DriveCycle\"\nfile = \"x.csv\"\n";
  const test::CliRun run = run_lever({"simulate", path, "--cycle", test_model("summary_cycle_trapezoid.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("several DriveCycle instances (a, b)"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace lever
