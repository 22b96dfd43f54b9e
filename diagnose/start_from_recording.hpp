// A recording starts where the car was, not where the netlist starts: a measured state whose
// instance has a `<name>_start` parameter (BatteryPack's SOC_start, T_start) starts at the value
// that a line fitted to the column's first 10 s gives at the first time. A measured temperature
// `T` also sets the instance's `T_amb`, if it has one: a car is taken to start soaked at its
// surroundings' temperature (docs/diagnose.md, "Inputs and measurements").
#pragma once
#include <string>
#include <vector>

#include "core/declarations.hpp"
#include "core/library.hpp"
#include "diagnose/recording.hpp"

namespace lever::diagnose {

// Sets the parameters on `netlist`'s top-level instances; returns "instance.parameter = value"
// for each one set. A column with no sample in the first 10 s sets nothing.
std::vector<std::string> start_from_recording(const Recording& recording, Netlist& netlist, const Library& library);

}  // namespace lever::diagnose
