// lever plot: a result read back (MAT and CSV as `lever simulate -o` writes them, a recording with
// units in its headers) is drawn with every sample, one panel per unit, in the units the file or
// the netlist gives; --signals globs, --panels and --x choose and group; a netlist's [plots] and
// [summary] are drawn from the file; bad input exits 2 naming the file (and line) and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "support/chart_page.hpp"
#include "support/run_lever.hpp"

namespace lever {
namespace {

using test::chart_columns;
using test::read_file;
using test::run_lever;
using test::ScratchDirectory;
using test::script_texts;
using test::test_model;

// tests/models/plots_signals.toml
double ramp(double t) { return t < 1 ? 0 : t < 5 ? 2 * (t - 1) / 4 : 2; }
double sine(double t) { return 1.5 * std::sin(2 * std::numbers::pi * 0.25 * t); }

std::string simulate_signals(const ScratchDirectory& dir, const std::string& result) {
  const test::CliRun run = run_lever({"simulate", test_model("plots_signals.toml"), "-o", dir.file(result)});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return dir.file(result);
}

std::string plot(const ScratchDirectory& dir, std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "plot");
  arguments.insert(arguments.end(), {"-o", dir.file("plot.html")});
  const test::CliRun run = run_lever(arguments);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return read_file(dir.file("plot.html"));
}

TEST(PlotCommand, AMatResultIsDrawnWithEverySampleInItsUnits) {
  const ScratchDirectory dir;
  const std::string mat = simulate_signals(dir, "run.mat");
  const std::string html = plot(dir, {mat, "--signals", "*.y"});
  // Signal ports carry no unit, so the file names none: a panel each, its axis saying so.
  const std::vector<std::string> specs = script_texts(html, "chart-spec");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_NE(specs[0].find("\"label\":\"ramp.y\",\"unit\":\"unit unknown\""), std::string::npos) << specs[0];
  const auto ramps = chart_columns(html, 0), sines = chart_columns(html, 1);
  ASSERT_EQ(ramps.size(), 2u);
  ASSERT_EQ(ramps[0].size(), 10001u);
  for (std::size_t k = 0; k < ramps[0].size(); k += 7) {
    EXPECT_NEAR(ramps[1][k], ramp(ramps[0][k]), 1e-6);
    EXPECT_NEAR(sines[1][k], sine(sines[0][k]), 1e-6);
  }
  // A MAT description's unit is used: the same run's resistor current is in A.
  ASSERT_EQ(run_lever({"simulate", test_model("rc_discharge.toml"), "-o", dir.file("rc.mat")}).exit_code, 0);
  const std::string rc = plot(dir, {dir.file("rc.mat"), "--signals", "resistor.i"});
  EXPECT_NE(script_texts(rc, "chart-spec").at(0).find("\"unit\":\"A\""), std::string::npos);
}

TEST(PlotCommand, OnePanelPerUnitFromTheNetlistForACsvThatHasNone) {
  const ScratchDirectory dir;
  const std::string csv = dir.file("rc.csv");
  ASSERT_EQ(run_lever({"simulate", test_model("rc_discharge.toml"), "-o", csv}).exit_code, 0);
  const std::string html =
      plot(dir, {csv, "--netlist", test_model("rc_discharge.toml"), "--signals", "capacitor.v,resistor.i,resistor.v"});
  const std::vector<std::string> specs = script_texts(html, "chart-spec");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_NE(specs[0].find("\"label\":\"capacitor.v\",\"unit\":\"V\""), std::string::npos) << specs[0];
  EXPECT_NE(specs[0].find("\"label\":\"resistor.v\",\"unit\":\"V\""), std::string::npos) << specs[0];
  EXPECT_NE(specs[1].find("\"label\":\"resistor.i\",\"unit\":\"A\""), std::string::npos) << specs[1];
}

TEST(PlotCommand, ARecordingIsDrawnInTheUnitsOfItsHeaders) {
  const ScratchDirectory dir;
  std::ofstream(dir.file("trip.csv")) << "# a recording\ntime [s],body.v [km/h],battery.P [kW]\n0,0,1.5\n1,36,\n2,72,-3\n";
  const std::string html = plot(dir, {dir.file("trip.csv")});
  const std::vector<std::string> specs = script_texts(html, "chart-spec");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_NE(specs[0].find("\"unit\":\"km/h\""), std::string::npos) << specs[0];
  const auto speed = chart_columns(html, 0), power = chart_columns(html, 1);
  EXPECT_EQ(speed[1], (std::vector<double>{0, 36, 72})) << "as written, not converted to m/s";
  EXPECT_EQ(power[1][0], 1.5);
  EXPECT_TRUE(std::isnan(power[1][1])) << "an empty cell is a missing sample";
}

TEST(PlotCommand, PanelsAndAnotherXAreAsAsked) {
  const ScratchDirectory dir;
  const std::string csv = simulate_signals(dir, "run.csv");
  EXPECT_EQ(script_texts(plot(dir, {csv, "--panels", "ramp.y;sine.y"}), "chart-spec").size(), 2u);
  // Against the ramp: points sorted by it, the sine beside the ramp value of its own row.
  const std::string html = plot(dir, {csv, "--signals", "sine.y", "--x", "ramp.y"});
  const std::string spec = script_texts(html, "chart-spec").at(0);
  EXPECT_NE(spec.find("\"scatter\":true"), std::string::npos);
  EXPECT_NE(spec.find("\"x\":{\"label\":\"ramp.y\""), std::string::npos) << spec;
  const auto columns = chart_columns(html, 0);
  ASSERT_EQ(columns[0].size(), 10001u);
  EXPECT_TRUE(std::is_sorted(columns[0].begin(), columns[0].end()));
  // Rows where the ramp climbs (1 < t < 5) are the only ones with 0 < ramp < 2: t = 1 + 2 * ramp.
  for (std::size_t k = 0; k < columns[0].size(); ++k)
    if (columns[0][k] > 0.01 && columns[0][k] < 1.99) {
      EXPECT_NEAR(columns[1][k], sine(1 + 2 * columns[0][k]), 1e-5);
    }
}

TEST(PlotCommand, TheNetlistsPlotsAndSummaryAreDrawnFromTheFile) {
  const ScratchDirectory dir;
  const std::string csv = simulate_signals(dir, "run.csv");
  const std::string html = plot(dir, {csv, "--netlist", test_model("plots_signals.toml")});
  for (const char* title : {"data-title=\"Ramp and sine\"", "data-title=\"Ramp in percent\"", "data-title=\"Areas\""})
    EXPECT_NE(html.find(title), std::string::npos) << title;
  // The area under the ramp, from the file's samples: 0.5 * 4 * 2 + 2 * 5.
  const std::string bar = "data-name=\"ramp\" data-value=\"";
  const std::size_t at = html.find(bar);
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::strtod(html.c_str() + at + bar.size(), nullptr), 14.0, 1e-6);
}

void expect_bad(const std::vector<std::string>& arguments, const std::string& message) {
  const ScratchDirectory dir;
  std::vector<std::string> all = {"plot"};
  all.insert(all.end(), arguments.begin(), arguments.end());
  for (std::string& a : all)
    if (a.rfind("DIR/", 0) == 0) a = dir.file(a.substr(4));
  std::ofstream(dir.file("bad.csv")) << "time,a\n0,1\n1,x\n";
  std::ofstream(dir.file("good.csv")) << "time,a\n0,1\n1,2\n";
  const test::CliRun run = run_lever(all);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
  EXPECT_EQ(dir.entries().size(), 2u) << "nothing written beside the inputs";
}

TEST(PlotCommand, BadInputIsAnInputErrorAndWritesNothing) {
  expect_bad({"DIR/bad.csv", "-o", "DIR/p.html"}, "bad.csv:3: column 2 ('a'): 'x' is not a number");
  expect_bad({"DIR/good.csv", "--signals", "nope*", "-o", "DIR/p.html"}, "--signals 'nope*': no signal of");
  expect_bad({"DIR/good.csv", "--panels", "a;b*", "-o", "DIR/p.html"}, "--panels 'b*': no signal of");
  expect_bad({"DIR/good.csv", "-o", "DIR/p.svg"}, "lever plot writes .html");
  expect_bad({test_model("table_points.csv"), "-o", "DIR/p.html"}, "the first column is 'u', expected time");
  expect_bad({test_model("plots_signals.toml"), "-o", "DIR/p.html"}, "unknown result format '.toml'");
  expect_bad({"DIR/bad.csv"}, "give -o FILE.html or --png FILE.png");
}

}  // namespace
}  // namespace lever
