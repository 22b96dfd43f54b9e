// Errors that name where they come from: file, line, column, component.
#pragma once
#include <stdexcept>
#include <string>

namespace lever {

struct SourceLoc {
  std::string file;
  int line = 0;    // 1-based, 0 = unknown
  int column = 0;  // 1-based, 0 = unknown
};

// Bad input from the user (netlist, library, command line): exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message, SourceLoc where = {}, std::string component = {})
      : std::runtime_error(message), where_(std::move(where)), component_(std::move(component)) {}
  const SourceLoc& where() const { return where_; }
  const std::string& component() const { return component_; }
  // "file:line:col: component 'x': message"
  std::string formatted() const {
    std::string out;
    if (!where_.file.empty()) {
      out += where_.file;
      if (where_.line > 0) out += ":" + std::to_string(where_.line);
      if (where_.column > 0) out += ":" + std::to_string(where_.column);
      out += ": ";
    }
    if (!component_.empty()) out += "component '" + component_ + "': ";
    out += what();
    return out;
  }

 private:
  SourceLoc where_;
  std::string component_;
};

// The numerics failed (solver could not continue): exit code 1.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lever
