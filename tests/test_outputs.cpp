// What `lever simulate` writes: MAT files read back with libmatio, CSV files replaced atomically,
// --signals choosing columns, and every named variable (eliminated as an alias or not) observable
// and obeying the equations of its component.
#include <gtest/gtest.h>
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace {

using lever::test::CliRun;
using lever::test::run_lever;
using lever::test::ScratchDirectory;
using lever::test::signal_list;
using lever::test::SignalTable;

const std::string kFirst = lever::test::source_path("models/msl/First.toml");
const std::string kSeriesResonance = lever::test::source_path("models/msl/SeriesResonance.toml");

// ---- reading a Modelica result file (dsres layout) with libmatio ----

using MatVariable = std::unique_ptr<matvar_t, decltype(&Mat_VarFree)>;

MatVariable read_mat_variable(mat_t* mat, const char* name) {
  MatVariable variable(Mat_VarRead(mat, name), &Mat_VarFree);
  if (!variable) throw std::runtime_error(std::string("libmatio cannot read '") + name + "'");
  return variable;
}

double element(const matvar_t& matrix, std::size_t row, std::size_t column) {
  return static_cast<const double*>(matrix.data)[column * matrix.dims[0] + row];  // column-major doubles
}

// Follows dataInfo as a plotting tool does: signal k is column |dataInfo(2,k)| of data_2 (data_2 is
// stored transposed, one column per time, so that is a row here), negated if dataInfo(2,k) < 0.
SignalTable read_dsres(const std::string& path) {
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (!mat) throw std::runtime_error("libmatio cannot open '" + path + "'");
  const std::unique_ptr<mat_t, decltype(&Mat_Close)> closer(mat, &Mat_Close);
  const MatVariable names = read_mat_variable(mat, "name");
  const MatVariable info = read_mat_variable(mat, "dataInfo");
  const MatVariable data = read_mat_variable(mat, "data_2");
  if (names->class_type != MAT_C_CHAR || info->class_type != MAT_C_DOUBLE || data->class_type != MAT_C_DOUBLE)
    throw std::runtime_error("unexpected matrix classes in '" + path + "'");
  SignalTable table;
  const auto* chars = static_cast<const char*>(names->data);
  for (std::size_t k = 0; k < names->dims[1]; ++k) {
    std::string name(chars + k * names->dims[0], names->dims[0]);
    name.erase(name.find_last_not_of(std::string(" \0", 2)) + 1);  // NUL or space padding
    const double matrix = element(*info, 0, k);
    const double column = element(*info, 1, k);
    if (!(matrix == 2 || (matrix == 0 && column == 1)))
      throw std::runtime_error("signal '" + name + "' is not in data_2 (dataInfo " + std::to_string(matrix) + ")");
    const std::size_t row = static_cast<std::size_t>(std::abs(column)) - 1;
    std::vector<double> values;
    for (std::size_t t = 0; t < data->dims[1]; ++t) values.push_back((column < 0 ? -1 : 1) * element(*data, row, t));
    table.names.push_back(name);
    table.columns.push_back(values);
  }
  return table;
}

// ---- identities between signals, checked on every row ----

class Row {
 public:
  Row(const SignalTable& table, std::size_t row) : table_(table), row_(row) {}
  double operator[](const std::string& name) const { return table_.column(name)[row_]; }
  double time() const { return table_.time()[row_]; }

 private:
  const SignalTable& table_;
  std::size_t row_;
};

struct Identity {
  std::string text;
  std::function<double(const Row&)> lhs, rhs;
};

// Each identity must hold to rounding at every row; reports the first row where it does not.
void expect_identities(const SignalTable& sim, const std::vector<Identity>& identities) {
  ASSERT_GT(sim.rows(), 1u);
  for (const Identity& identity : identities) {
    for (std::size_t k = 0; k < sim.rows(); ++k) {
      const Row row(sim, k);
      const double lhs = identity.lhs(row), rhs = identity.rhs(row);
      if (std::abs(lhs - rhs) > 1e-9 * std::max(std::abs(lhs), std::abs(rhs)) + 1e-12) {
        ADD_FAILURE() << identity.text << " fails at t = " << row.time() << ": " << lhs << " vs " << rhs;
        break;
      }
    }
  }
}

std::function<double(const Row&)> signal(const std::string& name) {
  return [name](const Row& row) { return row[name]; };
}
std::function<double(const Row&)> scaled(double factor, const std::string& name) {
  return [factor, name](const Row& row) { return factor * row[name]; };
}
std::function<double(const Row&)> constant(double value) {
  return [value](const Row&) { return value; };
}
// a == b for signals that alias elimination may have merged (or not).
Identity same(const std::string& a, const std::string& b) { return {a + " == " + b, signal(a), signal(b)}; }
Identity proportional(const std::string& a, double factor, const std::string& b) {
  return {a + " == " + std::to_string(factor) + " * " + b, signal(a), scaled(factor, b)};
}

SignalTable simulate_cli(const std::vector<std::string>& arguments) {
  const CliRun run = run_lever(arguments);
  if (run.exit_code != 0) throw std::runtime_error("lever " + signal_list(arguments) + " failed: " + run.err);
  return lever::test::parse_signal_csv(run.out, "lever simulate output");
}

// ---- tests ----

TEST(OutputsMat, NamesAndValuesEqualTheCsvOfTheSameRun) {
  const ScratchDirectory dir;
  const CliRun mat_run = run_lever({"simulate", kFirst, "--output", dir.file("first.mat")});
  ASSERT_EQ(mat_run.exit_code, 0) << mat_run.err;
  const CliRun csv_run = run_lever({"simulate", kFirst, "--output", dir.file("first.csv")});
  ASSERT_EQ(csv_run.exit_code, 0) << csv_run.err;

  const SignalTable mat = read_dsres(dir.file("first.mat"));
  const SignalTable csv = lever::test::read_signal_csv(dir.file("first.csv"));
  ASSERT_FALSE(mat.names.empty());
  EXPECT_EQ(mat.names.front(), "time");
  EXPECT_TRUE(mat.has("inertia3.w"));
  EXPECT_TRUE(mat.has("inertia2.a.w"));
  ASSERT_EQ(mat.names, csv.names);
  ASSERT_EQ(mat.rows(), csv.rows());
  EXPECT_EQ(mat.rows(), 2001u) << "0 to 1 s every 0.5 ms";
  for (std::size_t k = 0; k < csv.names.size(); ++k)
    for (std::size_t row = 0; row < csv.rows(); ++row)
      ASSERT_EQ(mat.columns[k][row], csv.columns[k][row]) << csv.names[k] << " at row " << row;  // %.17g round-trips
}

TEST(OutputsCsv, ReplacesTheFileAtomically) {
  const ScratchDirectory dir;
  const std::string path = dir.file("out.csv");
  { std::ofstream(path) << "old contents\n"; }
  const CliRun run = run_lever({"simulate", kFirst, "--output", path, "--signals", "inertia3.w"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"}) << "no temporary file may be left beside it";
  const SignalTable written = lever::test::read_signal_csv(path);
  EXPECT_EQ(written.names, (std::vector<std::string>{"time", "inertia3.w"}));
  EXPECT_EQ(written.rows(), 2001u);
}

TEST(OutputsCsv, FailedRunsLeaveNoFileBehind) {
  const ScratchDirectory dir;
  const std::string path = dir.file("out.csv");
  { std::ofstream(path) << "old contents\n"; }
  const CliRun unknown = run_lever({"simulate", kFirst, "--output", path, "--signals", "inertia3.w,no_such.signal"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no_such.signal"), std::string::npos) << unknown.err;
  EXPECT_EQ(lever::test::read_file(path), "old contents\n");

  const CliRun unwritable = run_lever({"simulate", kFirst, "--output", dir.file("missing/out.csv")});
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.err.find("missing/out.csv"), std::string::npos) << unwritable.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"});
}

TEST(OutputsSignals, SelectColumnsInTheOrderGiven) {
  const std::vector<std::string> chosen = {"inertia3.w", "damper.phi_rel", "spring.b.tau", "inertia1.phi"};
  const SignalTable selected = simulate_cli({"simulate", kFirst, "--signals", signal_list(chosen)});
  std::vector<std::string> header = {"time"};
  header.insert(header.end(), chosen.begin(), chosen.end());
  ASSERT_EQ(selected.names, header);
  const SignalTable everything = simulate_cli({"simulate", kFirst});
  ASSERT_EQ(selected.rows(), everything.rows());
  for (const std::string& name : header)
    for (std::size_t row = 0; row < selected.rows(); ++row)
      ASSERT_DOUBLE_EQ(selected.column(name)[row], everything.column(name)[row]) << name << " at row " << row;
}

TEST(OutputsObservable, EveryNamedVariableIsAnOutput) {
  for (const std::string& path : {kFirst, kSeriesResonance}) {
    const auto model = lever::load_model(path);
    std::set<std::string> named;
    // not der(x), not solver slots like "$cj", not the parameters' tape inputs
    for (const lever::FlatVariable& v : model->system.variables)
      if (v.derivative_of == lever::kNoVar && v.parameter < 0 && !v.name.starts_with("$")) named.insert(v.name);
    std::set<std::string> observable;
    for (lever::VarId v : model->observable_variables()) observable.insert(model->system.variables[v].name);
    EXPECT_EQ(observable, named) << path;
    for (const std::string& name : named) EXPECT_NO_THROW(model->signals(name)) << name;
  }
  // The default CLI output is all of them.
  const auto first = lever::load_model(kFirst);
  const SignalTable everything = simulate_cli({"simulate", kFirst, "--stop-time", "0.01"});
  std::set<std::string> columns(everything.names.begin() + 1, everything.names.end());
  std::set<std::string> named;
  for (lever::VarId v : first->observable_variables()) named.insert(first->system.variables[v].name);
  EXPECT_EQ(columns, named);
}

TEST(OutputsObservable, RotationalVariablesObeyTheirEquations) {
  // First: torque -> inertia1 -> gear (10) -> inertia2 -> spring (1e4) -> inertia3; damper (10) to ground.
  const SignalTable sim = simulate_cli({"simulate", kFirst});
  expect_identities(sim, {same("inertia2.a.w", "inertia2.w"),
                          same("inertia2.b.w", "inertia2.w"),
                          same("damper.a.w", "inertia2.w"),
                          same("spring.a.w", "inertia2.w"),
                          same("idealGear.b.w", "inertia2.w"),
                          same("inertia1.w", "idealGear.a.w"),
                          proportional("idealGear.a.w", 10.0, "idealGear.b.w"),
                          same("fixed.flange.w", "damper.b.w"),
                          {"fixed.flange.w == 0", signal("fixed.flange.w"), constant(0.0)},
                          proportional("damper.w_rel", -1.0, "inertia2.w"),
                          proportional("damper.tau", 10.0, "damper.w_rel"),
                          same("damper.b.tau", "damper.tau"),
                          proportional("damper.a.tau", -1.0, "damper.tau"),
                          proportional("fixed.flange.tau", -1.0, "damper.b.tau"),
                          {"spring.w_rel == inertia3.w - inertia2.w", signal("spring.w_rel"),
                           [](const Row& r) { return r["inertia3.w"] - r["inertia2.w"]; }},
                          proportional("spring.tau", 1e4, "spring.phi_rel"),
                          same("spring.b.tau", "spring.tau"),
                          proportional("spring.a.tau", -1.0, "spring.tau"),
                          proportional("inertia3.a.tau", -1.0, "spring.b.tau"),
                          {"inertia3.b.tau == 0 (unconnected)", signal("inertia3.b.tau"), constant(0.0)},
                          {"inertia2.b.tau == -(spring.a.tau + damper.a.tau)", signal("inertia2.b.tau"),
                           [](const Row& r) { return -(r["spring.a.tau"] + r["damper.a.tau"]); }},
                          proportional("idealGear.b.tau", -10.0, "idealGear.a.tau"),
                          proportional("inertia2.a.tau", -1.0, "idealGear.b.tau"),
                          proportional("inertia1.b.tau", -1.0, "idealGear.a.tau"),
                          {"torque.tau == 10*sin(2*pi*5*t)", signal("torque.tau"),
                           [](const Row& r) { return 10 * std::sin(2 * std::numbers::pi * 5 * r.time()); }},
                          same("sine.y", "torque.tau"),
                          proportional("torque.flange.tau", -1.0, "torque.tau"),
                          proportional("inertia1.a.tau", -1.0, "torque.flange.tau")});
}

TEST(OutputsObservable, ElectricalVariablesObeyTheirEquations) {
  // SeriesResonance loop 1: sineVoltage -> inductor1 -> capacitor1 -> resistor1 (0.5 Ohm) -> ground1.
  const std::vector<std::string> names = {
      "inductor1.i",     "inductor1.p.i",     "inductor1.n.v", "inductor1.v",   "capacitor1.i",    "capacitor1.p.v",
      "capacitor1.v",    "resistor1.p.i",     "resistor1.n.i", "resistor1.i",   "resistor1.v",     "resistor1.p.v",
      "ground1.p.v",     "sineVoltage.p.i",   "sineVoltage.i", "sineVoltage.v", "sineVoltage.phi", "sineVoltage.f",
      "cosineVoltage.v", "cosineVoltage.phi", "inductor2.i",   "resistor2.p.i"};
  const SignalTable sim =
      simulate_cli({"simulate", kSeriesResonance, "--stop-time", "0.2", "--signals", signal_list(names)});
  expect_identities(sim,
                    {same("resistor1.p.i", "inductor1.i"),
                     same("capacitor1.i", "inductor1.i"),
                     same("resistor1.i", "inductor1.i"),
                     same("inductor1.p.i", "inductor1.i"),
                     proportional("resistor1.n.i", -1.0, "inductor1.i"),
                     proportional("sineVoltage.p.i", -1.0, "inductor1.i"),
                     same("sineVoltage.i", "sineVoltage.p.i"),
                     proportional("resistor1.v", 0.5, "resistor1.i"),
                     same("resistor1.p.v", "resistor1.v"),
                     {"ground1.p.v == 0", signal("ground1.p.v"), constant(0.0)},
                     {"capacitor1.p.v == capacitor1.v + resistor1.p.v", signal("capacitor1.p.v"),
                      [](const Row& r) { return r["capacitor1.v"] + r["resistor1.p.v"]; }},
                     same("inductor1.n.v", "capacitor1.p.v"),
                     {"sineVoltage.v == inductor1.v + capacitor1.v + resistor1.v (KVL)", signal("sineVoltage.v"),
                      [](const Row& r) { return r["inductor1.v"] + r["capacitor1.v"] + r["resistor1.v"]; }},
                     {"sineVoltage.v == sin(sineVoltage.phi)", signal("sineVoltage.v"),
                      [](const Row& r) { return std::sin(r["sineVoltage.phi"]); }},
                     {"sineVoltage.f == 200*t", signal("sineVoltage.f"), [](const Row& r) { return 200 * r.time(); }},
                     {"cosineVoltage.v == cos(cosineVoltage.phi)", signal("cosineVoltage.v"),
                      [](const Row& r) { return std::cos(r["cosineVoltage.phi"]); }},
                     same("cosineVoltage.phi", "sineVoltage.phi"),
                     same("resistor2.p.i", "inductor2.i")});
}

}  // namespace
