// Parameters as tape inputs: a free parameter is changed on a compiled model without a rebuild,
// and a parameter whose value shapes the structure is folded in and reported as structural.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "support/run_lever.hpp"

namespace lever {
namespace {

using test::ScratchDirectory;

const FlatParameter* find(const FlatSystem& sys, const std::string& name) {
  for (const FlatParameter& p : sys.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

double column_at(const Results& r, const std::string& name, std::size_t row) {
  for (std::size_t c = 0; c < r.names.size(); ++c)
    if (r.names[c] == name) return r.at(row, c);
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

TEST(Parameters, RcResistanceChangedOnTheCompiledModelFollowsTheClosedForm) {
  const auto model = load_model(test::test_model("rc_discharge.toml"));
  const std::size_t r = model->dae->find_parameter("resistor.R");
  ASSERT_NE(r, CompiledDae::npos);
  EXPECT_TRUE(model->dae->parameter(r).tunable);
  EXPECT_EQ(model->dae->parameter(r).unit, "Ohm");
  DaeContext run(*model->dae);
  run.set_parameter(r, 2000.0);  // R*C = 2 s
  const Results results = simulate(run, options_from(model->netlist.settings), model->observable_variables());
  for (std::size_t k = 0; k < results.time.size(); k += 50) {
    const double t = results.time[k];
    EXPECT_NEAR(column_at(results, "capacitor.v", k), 10.0 * std::exp(-t / 2.0), 1e-6) << "t = " << t;
  }
}

// A small library whose parameters each play one part: a gain (tunable), a switch read by a
// branch, a start value, and a time constant whose value 0 turns a state into an algebraic unknown.
constexpr const char* kLibrary = R"(
[Parts]
doc = "x decays at rate a; y is a*x when use_a > 0; z lags x by J (none when J = 0)."
parameters = { a = { default = 2.0, unit = "1/s" }, use_a = { default = 1.0 }, x0 = { default = 3.0 }, J = { default = 0.0, unit = "s" }, half_a = { default = "a/2", unit = "1/s" } }
variables = { x = { start = "x0", fixed = true }, y = {}, z = {}, w = {} }
equations = ["der(x) = -a*x", "y = if use_a > 0 then a*x else 0", "J*der(z) + z = x", "w = half_a*x"]
)";

constexpr const char* kNetlist = R"(
[model]
name = "ParameterRoles"
library = ["parts.toml"]

[settings]
stop_time = 1.0
interval = 0.1
rtol = 1e-9

[components.parts]
type = "Parts"
)";

struct PartsModel {
  ScratchDirectory dir;
  std::unique_ptr<Model> model;
  PartsModel() {
    std::ofstream(dir.file("parts.toml")) << kLibrary;
    std::ofstream(dir.file("net.toml")) << kNetlist;
    model = load_model(dir.file("net.toml"));
  }
};

TEST(Parameters, EachParameterIsTunableOrStructuralForItsReason) {
  PartsModel m;
  const FlatSystem& sys = m.model->system;
  ASSERT_NE(find(sys, "parts.a"), nullptr);
  EXPECT_TRUE(find(sys, "parts.a")->tunable);
  EXPECT_FALSE(find(sys, "parts.use_a")->tunable);
  EXPECT_NE(find(sys, "parts.use_a")->structural_reason.find("branch"), std::string::npos);
  EXPECT_FALSE(find(sys, "parts.x0")->tunable);
  EXPECT_NE(find(sys, "parts.x0")->structural_reason.find("start value of parts.x"), std::string::npos);
  EXPECT_FALSE(find(sys, "parts.J")->tunable);  // J = 0: z is algebraic, not a state
  EXPECT_NE(find(sys, "parts.J")->structural_reason.find("structure"), std::string::npos);
  const FlatParameter* half = find(sys, "parts.half_a");
  ASSERT_NE(half, nullptr);
  EXPECT_TRUE(half->derived);
  EXPECT_TRUE(half->tunable);
  EXPECT_EQ(m.model->layout.n_states, 1u);  // x only: J = 0 was folded in
}

TEST(Parameters, ADerivedParameterFollowsTheOneItReads) {
  PartsModel m;
  DaeContext run(*m.model->dae);
  run.set_parameter(m.model->dae->find_parameter("parts.a"), 4.0);
  const Results r = simulate(run, options_from(m.model->netlist.settings), m.model->observable_variables());
  const std::size_t last = r.time.size() - 1;
  const double x = 3.0 * std::exp(-4.0 * r.time[last]);
  EXPECT_NEAR(column_at(r, "parts.x", last), x, 1e-7);
  EXPECT_NEAR(column_at(r, "parts.y", last), 4.0 * x, 1e-7);
  EXPECT_NEAR(column_at(r, "parts.w", last), 2.0 * x, 1e-7);  // half_a = a/2 follows a
  EXPECT_NEAR(column_at(r, "parts.z", last), x, 1e-7);
}

TEST(Parameters, SettingAStructuralParameterNeedsARebuild) {
  PartsModel m;
  EXPECT_EQ(m.model->dae->find_parameter("parts.half_a"), CompiledDae::npos);  // derived: not an input
  const std::size_t j = m.model->dae->find_parameter("parts.J");
  ASSERT_NE(j, CompiledDae::npos);
  DaeContext run(*m.model->dae);
  EXPECT_THROW(run.set_parameter(j, 1.0), InputError);
}

// A tunable coefficient is nonzero to the structural analysis: R*i = v is solved for i, so the
// symbolic model has exactly the unknowns of the folded one.
TEST(Parameters, ATunableCoefficientIsSolvedForAsAConstantOneWas) {
  const auto model = load_model(test::test_model("rc_discharge.toml"));
  EXPECT_EQ(model->layout.size(), 1u);  // the capacitor's voltage; the current is explicit
}

TEST(Parameters, InspectListsEveryParameterWithItsRole) {
  PartsModel m;
  const test::CliRun run = test::run_lever({"inspect", m.dir.file("net.toml"), "--parameters"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("parameters (5, 1 tunable)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("parts.a = 2 [1/s]  tunable"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("parts.use_a = 1  structural: chooses a branch"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("parts.half_a = 1 [1/s]  derived = 0.5*parts.a"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace lever
