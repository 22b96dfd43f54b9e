// Flattening: instances -> scalar variables and equations, connections -> connection equations.
#pragma once
#include <string>

#include "core/declarations.hpp"
#include "core/flat_system.hpp"
#include "core/library.hpp"

namespace lever {

// Instantiates every component (recursively through composite types), lowers their equations,
// and adds the connection equations: across variables equal, through variables summing to zero,
// the through variable of an unconnected port zero, each signal input equal to its driving output.
// Checks that every electrical circuit has a ground.
FlatSystem flatten(const Netlist& netlist, const Library& library);

// Applies a command-line override "inst.param=value" (value as it would be written in TOML
// without quotes: "2.5", "0.1 kg*m^2", "data.csv").
void set_parameter(Netlist& netlist, const std::string& assignment);

}  // namespace lever
