// Partials and `extends` (docs/writing-components.md), optional ports, and named libraries: a type
// extending a partial behaves as if it had written the partial's declarations itself, and every
// mistake names the file and line of the `extends` entry at fault.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/library.hpp"
#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"

namespace lever {
namespace {

using test::ScratchDirectory;

std::string write(const ScratchDirectory& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.file(name)) << text;
  return dir.file(name);
}

// The line of `needle` in `text` (1-based).
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  int line = 1;
  for (std::size_t k = 0; k < at; ++k) line += text[k] == '\n';
  return line;
}

InputError load_error(const std::string& path) {
  try {
    load_model(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error loading " << path;
  return InputError("none");
}

// A conductance written over OnePort in a user library: C*dv/dt = -G*v, v = V0*exp(-G*t/C).
TEST(Extends, UserTypeOverOnePortDischargesACapacitorAsTheClosedForm) {
  ScratchDirectory dir;
  write(dir, "parts.toml", R"(
[Conductance]
extends = "OnePort"
doc = "i = G*v"
parameters = { G = { default = 1.0, unit = "S" } }
variables = { v = { start = 1.0, doc = "the drop" } }
equations = ["i = G*v"]
)");
  const std::string net = write(dir, "net.toml", R"(
[model]
library = ["parts.toml"]
[settings]
stop_time = 2.0
interval = 0.1
[components.g]
type = "Conductance"
G = 0.5
[components.c]
type = "Capacitor"
C = 0.25
v = { start = 3.0, fixed = true }
[components.gnd]
type = "Ground"
[connections]
top = ["c.p", "g.p"]
bottom = ["c.n", "g.n", "gnd.p"]
)");
  const auto model = load_model(net);
  // the refined variable keeps the partial's unit and takes its own start and doc
  const FlatVariable& v = model->system.variables[model->system.find("g.v")];
  EXPECT_EQ(v.unit, "V");
  const ComponentType* type = model->library.find("Conductance");
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->find_variable("v")->doc, "the drop");
  ASSERT_NE(type->find_variable("v")->start, std::nullopt);
  EXPECT_EQ(type->extends, (std::vector<std::string>{"TwoPin", "OnePort"}));
  const test::SignalTable sim = test::to_signal_table(test::simulate_netlist(net));
  for (double t : {0.5, 1.0, 2.0}) {
    const double expected = 3.0 * std::exp(-0.5 * t / 0.25);
    EXPECT_NEAR(test::interpolate(sim.time(), sim.column("c.v"), t), expected, 1e-4 * expected) << t;
    EXPECT_NEAR(test::interpolate(sim.time(), sim.column("g.i"), t), 0.5 * expected, 1e-4 * expected) << t;
  }
}

TEST(Extends, AMissingPartialIsAnErrorAtItsExtendsEntry) {
  ScratchDirectory dir;
  const std::string text = "[Leak]\nextends = \"OnePrt\"\nequations = [\"i = v\"]\n";
  const std::string lib = write(dir, "parts.toml", text);
  const std::string net = write(dir, "net.toml", "[model]\nlibrary = [\"parts.toml\"]\n[components.x]\ntype = \"Ground\"\n");
  const InputError e = load_error(net);
  EXPECT_EQ(e.where().file, lib);
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("'OnePrt'"), std::string::npos) << e.what();
}

TEST(Extends, ACycleIsAnErrorNamingTheChain) {
  ScratchDirectory dir;
  const std::string text = "[A]\npartial = true\nextends = \"B\"\n\n[B]\npartial = true\nextends = \"A\"\n";
  const std::string lib = write(dir, "parts.toml", text);
  const std::string net = write(dir, "net.toml", "[model]\nlibrary = [\"parts.toml\"]\n[components.x]\ntype = \"Ground\"\n");
  const InputError e = load_error(net);
  EXPECT_EQ(e.where().file, lib);
  EXPECT_TRUE(e.where().line == 3 || e.where().line == 7) << e.where().line;
  EXPECT_NE(std::string(e.what()).find("cyclic extends: A -> B -> A"), std::string::npos) << e.what();
}

TEST(Extends, APartialCannotBeInstantiated) {
  ScratchDirectory dir;
  const std::string text = "[components.x]\ntype = \"OnePort\"\n";
  const std::string net = write(dir, "net.toml", text);
  const InputError e = load_error(net);
  EXPECT_EQ(e.where().line, line_of(text, "type = "));
  EXPECT_NE(std::string(e.what()).find("partial"), std::string::npos) << e.what();
}

TEST(Extends, AnInheritedPortDeclaredAgainIsAnError) {
  ScratchDirectory dir;
  const std::string text = "[Twice]\nextends = \"OnePort\"\nports = { p = \"electrical\" }\nequations = [\"v = 0\"]\n";
  write(dir, "parts.toml", text);
  const std::string net = write(dir, "net.toml", "[model]\nlibrary = [\"parts.toml\"]\n[components.x]\ntype = \"Ground\"\n");
  const InputError e = load_error(net);
  EXPECT_EQ(e.where().line, 3);
  EXPECT_NE(std::string(e.what()).find("port 'p'"), std::string::npos) << e.what();
}

// Every one-port of the standard library has its voltage and current from OnePort.
TEST(Extends, StandardComponentsUseThePartials) {
  const Library library = Library::standard();
  for (const char* name : {"Resistor", "Capacitor", "Inductor", "ConstantVoltage", "SignalVoltage", "ConstantCurrent",
                           "SignalCurrent", "SineVoltage", "CCCVCharger", "MotorGenerator"}) {
    const ComponentType* t = library.find(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_NE(std::find(t->extends.begin(), t->extends.end(), "OnePort"), t->extends.end()) << name;
  }
  for (const char* name : {"Spring", "Damper", "SpringDamper", "Clutch", "OneWayClutch"})
    EXPECT_NE(std::find(library.find(name)->extends.begin(), library.find(name)->extends.end(), "PartialCompliant"),
              library.find(name)->extends.end())
        << name;
}

// A torque source between two free inertias: the flange gets tau, its support -tau (MSL's
// useSupport = true); with the support left unconnected the housing takes the reaction.
TEST(Extends, AnOptionalSupportTakesTheReactionOnlyWhenConnected) {
  ScratchDirectory dir;
  const std::string common = R"(
[settings]
stop_time = 1.0
interval = 0.1
[components.tau]
type = "Constant"
k = 2.0
[components.src]
type = "TorqueSource"
[components.rotor]
type = "Inertia"
J = 0.5
[components.stator]
type = "Inertia"
J = 4.0
[connections]
cmd = ["tau.y", "src.tau"]
out = ["src.flange", "rotor.a"]
)";
  const std::string with = write(dir, "with.toml", common + "back = [\"src.support\", \"stator.a\"]\n");
  const std::string without = write(dir, "without.toml", common);
  const test::SignalTable a = test::to_signal_table(test::simulate_netlist(with));
  EXPECT_NEAR(a.column("rotor.w").back(), 2.0 / 0.5 * 1.0, 1e-6);
  EXPECT_NEAR(a.column("stator.w").back(), -2.0 / 4.0 * 1.0, 1e-6);
  const test::SignalTable b = test::to_signal_table(test::simulate_netlist(without));
  EXPECT_NEAR(b.column("rotor.w").back(), 4.0, 1e-6);
  EXPECT_NEAR(b.column("stator.w").back(), 0.0, 1e-12);
  EXPECT_NEAR(b.column("src.support.w").back(), 0.0, 1e-12);
  EXPECT_NEAR(b.column("src.support.tau").back(), 2.0, 1e-9) << "the housing's reaction";
}

TEST(NamedLibraries, ACircuitDoesNotLoadTheVehicleLibraries) {
  const auto rc = load_model(test::test_model("rc_discharge.toml"));
  EXPECT_EQ(rc->library.find("EVController"), nullptr);
  EXPECT_EQ(rc->library.find("ConstantLoad"), nullptr);
  const auto volt = load_model(test::source_path("models/volt_ev.toml"));
  EXPECT_NE(volt->library.find("EVController"), nullptr);
}

TEST(NamedLibraries, AnUnknownNameIsAnErrorListingTheNames) {
  ScratchDirectory dir;
  const std::string text = "[model]\nlibrary = [\"vehicle\"]\n[components.x]\ntype = \"Ground\"\n";
  const std::string net = write(dir, "net.toml", text);
  const InputError e = load_error(net);
  EXPECT_EQ(e.where().file, net);
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("effects, vehicles"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace lever
