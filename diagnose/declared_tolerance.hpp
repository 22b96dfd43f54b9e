// A netlist's [diagnose] section: how far `lever diagnose` may trust the model as written where its
// author knows it is uncertain (docs/netlist-format.md, "Diagnose").
//   level_tolerance:     how far the model's own level of a measured channel may sit from the
//                        truth (a proxy cell's open-circuit curve);
//   parameter_tolerance: how far one of the parameters diagnose calibrates may be off, as a
//                        fraction of its value (the proxy cell's resistance level).
// Both are calibration, free in every fit as well as in judging it, and never named as effects.
#pragma once
#include <map>
#include <string>

#include "core/error.hpp"
#include "core/model.hpp"

namespace lever::diagnose {

struct DeclaredTolerances {
  std::map<std::string, double> level;      // channel -> tolerance (SI, > 0)
  std::map<std::string, double> parameter;  // "instance.parameter" -> fraction of its value (> 0)
  std::map<std::string, SourceLoc> where;   // each key's line, for what is checked later

  // The fraction `instance.parameter` is trusted to: the declared one if larger, else `otherwise`.
  double fraction(const std::string& instance, const std::string& parameter, double otherwise) const;
};

// From the netlist at `netlist_path` (through a variant's bases), whose variables and instances
// `model` holds. A key that names no variable or no parameter of an instance, a value that is not
// a positive quantity of its kind, another setting: InputError at its line.
DeclaredTolerances declared_tolerances(const std::string& netlist_path, const Model& model);

}  // namespace lever::diagnose
