// Validators for numeric command-line options: a NaN, an infinity or a value out of range is
// refused while the command line is read (exit 2 naming the option), before any file is opened.
#pragma once
#include <CLI/CLI.hpp>

#include "core/number_checks.hpp"

namespace lever::cli {

// "--rtol: rtol = -1 must be > 0" style messages; `range` as in core/number_checks.hpp.
CLI::Validator number_in(NumberRange range);

}  // namespace lever::cli
