// assert(condition, "message") and assert(condition, "message", warning) in a component's
// equations (Modelica's assert, its level AssertionLevel.error or .warning): not an equation but a
// check of the solution, evaluated at every output time of a run.
#pragma once
#include <optional>
#include <string>
#include <string_view>

#include "core/parser.hpp"

namespace lever {

struct AssertAst {
  Ast condition;
  std::string message;
  bool warning = false;  // level warning: reported once, the run goes on; error: the run stops
};

// nullopt when `text` is not an assert (it is then an equation); a malformed assert is an
// InputError with the column of the fault, as parse_equation's are.
std::optional<AssertAst> parse_assert(std::string_view text);

}  // namespace lever
