// A parameter value that diagnose writes into a netlist itself (a recording's table, a start
// value, a fitted parameter): SI as given, located at what it came from for messages.
#pragma once
#include <string>
#include <variant>

#include "core/declarations.hpp"

namespace lever::diagnose {

inline WrittenValue generated_value(std::variant<double, std::string, bool> value, const std::string& where) {
  WrittenValue w;
  w.value = std::move(value);
  w.where = SourceLoc{where, 0, 0};
  w.base_dir = ".";
  return w;
}

}  // namespace lever::diagnose
