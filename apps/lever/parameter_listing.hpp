// `lever inspect --parameters`: every declared parameter, its value and unit, and whether a
// compiled model can change it (tunable) or its value shapes the structure (and why).
#pragma once
#include <ostream>

#include "core/flat_system.hpp"

namespace lever::cli {

void print_parameters(std::ostream& out, const FlatSystem& sys);

}  // namespace lever::cli
