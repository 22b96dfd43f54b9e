// A netlist's [modes]: the operating modes of a drive unit, each naming the friction elements that
// stick in it (docs/netlist-format.md#modes). `lever inspect --constraints --mode NAME` reads them
// to list the constraint forces that act in one mode.
#pragma once
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/model.hpp"

namespace lever::cli {

struct DriveMode {
  std::string name;
  std::string doc;
  double value = 0;                  // the mode signal's value in this mode
  std::vector<std::string> locked;   // instances (friction elements) that stick
  SourceLoc where;
};

struct DriveModes {
  std::string signal;  // the variable that says which mode is on ("controller.mode"), may be empty
  std::vector<DriveMode> modes;
  const DriveMode* find(const std::string& name) const;
};

// Reads [modes] through the netlist's bases and checks it against the model: each `locked` name
// an instance, the signal a variable. A netlist without [modes] gives none. Errors are InputErrors
// at the offending line.
DriveModes read_drive_modes(const std::string& netlist_path, const Model& model);

// Whether a constraint force declared by `component` (an instance path) acts in `mode`: forces of
// the instances some mode lists as locked act only in the modes that lock them; the others (a
// planetary's tooth force) always.
bool constraint_acts_in(const std::string& component, const DriveMode& mode, const DriveModes& all);

}  // namespace lever::cli
