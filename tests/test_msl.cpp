// The Modelica examples rebuilt in models/msl/ against the Modelica Association's reference results
// (tests/reference/msl/, computed with Dymola), compared the way Modelica's regression suite does:
// every reference signal must stay inside a tube around the reference at every reference time.
// The same comparison runs on the library and on the `lever` command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/tube.hpp"

namespace {

using lever::test::signal_list;
using lever::test::SignalTable;
using lever::test::worst_point;
using lever::test::WorstPoint;

struct Example {
  std::string name;
  int components;      // counted by hand in the netlist
  int differentiated;  // equations index reduction must differentiate (by hand: First's gear couples two inertias)
  std::vector<std::string> provenance;  // "from" lines inspect must show: equation text as in components/*.toml
};

const std::vector<Example>& examples() {
  static const std::vector<Example> all = {
      {"First",
       9,
       1,
       {"from inertia3: J*der(w) = a.tau + b.tau", "from idealGear: a.w = ratio*b.w (differentiated 1x)"}},
      {"SeriesResonance", 12, 0, {"from inductor1: v = L*der(i)", "from capacitor2: i = C*der(v)"}},
      {"TwoMasses", 5, 0, {"from mass1: C*der(T) = port.Q", "from conduction: Q_flow = G*dT"}},
      {"Rectifier", 17, 1, {"from IdealDiode1: off = (s < 0)", "from Inductor2: v = L*der(i)"}},
      {"Backlash", 6, 0, {"from elastoBacklash: tau_d = d*w_rel", "from springDamper: tau = c*(phi_rel - phi_rel0) + d*w_rel"}},
      {"DCPM_Start", 9, 0, {"from dcpm.airGapDC: v = psi_e*w", "from dcpm.la: v = L*der(i)"}},
      {"CharacteristicIdealDiodes", 10, 0, {"from Ideal: off = (s < 0)", "from With_Ron_Goff_Vknee: v = s*(if off then 1 else Ron) + Vknee"}},
  };
  return all;
}

void PrintTo(const Example& e, std::ostream* out) { *out << e.name; }

std::string netlist(const Example& e) { return lever::test::source_path("models/msl/" + e.name + ".toml"); }

SignalTable reference(const Example& e) {
  return lever::test::read_signal_csv(lever::test::source_path("tests/reference/msl/" + e.name + ".csv"));
}

std::vector<std::string> reference_signals(const SignalTable& table) {
  std::vector<std::string> names(table.names.begin() + 1, table.names.end());  // all but time
  return names;
}

void expect_inside_tube(const SignalTable& ref, const SignalTable& sim, const std::string& what) {
  ASSERT_GT(sim.rows(), 1u) << what;
  ASSERT_LE(sim.time().front(), ref.time().front()) << what << " starts after the reference";
  ASSERT_GE(sim.time().back(), ref.time().back()) << what << " stops before the reference";
  // The netlists' output interval is the reference's, so no interpolation error should enter. A
  // reference with events also has rows at the event instants, off the grid: those are compared
  // with the simulation interpolated.
  const double interval = ref.time()[1] - ref.time()[0];
  for (double t : ref.time()) {
    if (std::abs(t / interval - std::round(t / interval)) > 1e-6) continue;  // an event row
    const auto nearest = std::lower_bound(sim.time().begin(), sim.time().end(), t - 1e-12);
    ASSERT_TRUE(nearest != sim.time().end() && std::abs(*nearest - t) <= 1e-12)
        << what << " has no output at the reference time " << t;
  }
  for (const std::string& name : reference_signals(ref)) {
    ASSERT_TRUE(sim.has(name)) << what << " has no signal '" << name << "'";
    const WorstPoint w = worst_point(ref, sim, name);
    EXPECT_LE(w.ratio, 1.0) << what << ": '" << name << "' leaves the tube; worst |sim - ref| / tube = " << w.ratio
                            << " at t = " << w.time << " (sim " << w.simulated << ", reference " << w.expected
                            << ", tube +-" << w.tube << ")";
  }
}

// "  states                   8" -> counts["states"] = 8 (the first number on each line).
std::map<std::string, long> printed_counts(const std::string& text) {
  std::map<std::string, long> counts;
  const std::regex line(R"(^\s+([a-z][a-z ()]*?)\s+(\d+))");
  std::istringstream in(text);
  for (std::string row; std::getline(in, row);) {
    std::smatch m;
    if (std::regex_search(row, m, line)) counts[m[1]] = std::stol(m[2]);
  }
  return counts;
}

class MslExample : public ::testing::TestWithParam<Example> {};

TEST_P(MslExample, LibraryStaysInsideReferenceTube) {
  const Example& e = GetParam();
  const SignalTable sim = lever::test::to_signal_table(lever::test::simulate_netlist(netlist(e)));
  expect_inside_tube(reference(e), sim, e.name + " (library)");
}

TEST_P(MslExample, CliSimulateStaysInsideReferenceTube) {
  const Example& e = GetParam();
  const SignalTable ref = reference(e);
  const std::vector<std::string> signals = reference_signals(ref);
  const lever::test::CliRun run = lever::test::run_lever({"simulate", netlist(e), "--signals", signal_list(signals)});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const SignalTable sim = lever::test::parse_signal_csv(run.out, "lever simulate " + e.name);
  std::vector<std::string> expected_header = {"time"};
  expected_header.insert(expected_header.end(), signals.begin(), signals.end());
  EXPECT_EQ(sim.names, expected_header);
  expect_inside_tube(ref, sim, e.name + " (lever simulate)");
}

TEST_P(MslExample, CliCheckPrintsTheSystemsCounts) {
  const Example& e = GetParam();
  const lever::test::CliRun run = lever::test::run_lever({"check", netlist(e)});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("model " + e.name + ": ok"), std::string::npos) << run.out;
  std::map<std::string, long> counts = printed_counts(run.out);
  for (const char* key : {"components", "variables (flattened)", "equations (flattened)", "aliases removed", "unknowns",
                          "equations differentiated", "states", "solver unknowns"})
    ASSERT_TRUE(counts.count(key)) << "lever check does not print '" << key << "':\n" << run.out;
  EXPECT_EQ(counts["components"], e.components) << run.out;
  EXPECT_EQ(counts["equations differentiated"], e.differentiated) << run.out;

  // The printed counts are the library's, and add up.
  const auto model = lever::load_model(netlist(e));
  EXPECT_EQ(counts["variables (flattened)"], static_cast<long>(model->layout.flat_variables)) << run.out;
  EXPECT_EQ(counts["equations (flattened)"], static_cast<long>(model->layout.flat_equations)) << run.out;
  EXPECT_EQ(counts["states"], static_cast<long>(model->layout.n_states)) << run.out;
  EXPECT_EQ(counts["solver unknowns"], static_cast<long>(model->layout.size())) << run.out;
  std::smatch split;
  ASSERT_TRUE(std::regex_search(run.out, split, std::regex(R"((\d+) differential, (\d+) algebraic)"))) << run.out;
  EXPECT_EQ(std::stol(split[1]) + std::stol(split[2]), counts["solver unknowns"]) << run.out;
}

TEST_P(MslExample, CliInspectListsEquationsWithProvenance) {
  const Example& e = GetParam();
  const lever::test::CliRun run = lever::test::run_lever({"inspect", netlist(e)});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::smatch header;
  ASSERT_TRUE(std::regex_search(run.out, header, std::regex(R"(equations \((\d+)\):)"))) << run.out;
  const long listed = std::stol(header[1]);
  EXPECT_GT(listed, 0);

  // Every equation line is followed by its provenance: "from <component>: <text> ... [file:line]".
  std::istringstream in(run.out);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const std::regex equation(R"(^  \[(explicit|residual|constraint|discrete)\] 0 = )");
  const std::regex provenance(R"(^      from \S.*: .*\[[^\]]+\.toml:[1-9]\d*\]$)");
  long equations = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (!std::regex_search(lines[k], equation)) continue;
    ++equations;
    ASSERT_LT(k + 1, lines.size()) << "equation without provenance: " << lines[k];
    EXPECT_TRUE(std::regex_search(lines[k + 1], provenance)) << "after " << lines[k] << "\n  got: " << lines[k + 1];
  }
  EXPECT_EQ(equations, listed);
  for (const std::string& expected : e.provenance) EXPECT_NE(run.out.find(expected), std::string::npos) << expected;

  // The variables section lists every signal the reference compares.
  const std::size_t variables = run.out.find("\nvariables:\n");
  ASSERT_NE(variables, std::string::npos) << run.out;
  for (const std::string& name : reference_signals(reference(e)))
    EXPECT_NE(run.out.find("\n  " + name + " ", variables), std::string::npos) << name;
}

INSTANTIATE_TEST_SUITE_P(Msl, MslExample, ::testing::ValuesIn(examples()),
                         [](const ::testing::TestParamInfo<Example>& info) { return info.param.name; });

}  // namespace
