// Netlist forms a user writes naturally must mean what the docs say.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/model.hpp"
#include "solvers/simulator.hpp"

namespace lever {
namespace {

std::string write_netlist(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("lever_netlist_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

double start_of(const Model& m, const std::string& name) { return m.system.variables[m.system.find(name)].start; }

TEST(NetlistReading, DottedStartKeysNameVariablesOfPortsAndInnerInstances) {
  // An unquoted a.w = {...} is nested tables in TOML; it must reach the port variable a.w.
  const std::string path = write_netlist("dotted.toml", R"(
[components.shaft]
type = "Inertia"
a.w = { start = 3.0, fixed = true }
)");
  auto model = load_model(path);
  const VarId w = model->system.find("shaft.w");
  ASSERT_NE(w, kNoVar);
  // a.w and w are aliases: the fixed start moved to the kept variable.
  EXPECT_DOUBLE_EQ(model->system.variables[w].start, 3.0);
  EXPECT_TRUE(model->system.variables[w].fixed);
}

TEST(NetlistReading, StartValuesReachVariablesInsideCompositeTypes) {
  const std::string lib = write_netlist("pair.toml", R"(
[Pair]
doc = "Two inertias on one shaft."
ports = { a = "rotational" }
components = { first = { type = "Inertia" }, second = { type = "Inertia" } }
connections = [["a", "first.a"], ["first.b", "second.a"]]
)");
  const std::string path = write_netlist("composite.toml", R"(
[model]
library = ["pair.toml"]
[components.p]
type = "Pair"
"second.phi" = { start = 0.25, fixed = true }
)");
  auto model = load_model(path);
  EXPECT_DOUBLE_EQ(start_of(*model, "p.second.phi"), 0.25);
}

}  // namespace
}  // namespace lever
