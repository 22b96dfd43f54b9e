// Alias elimination: trivial equations a = b, a = -b and a = constant leave the system, and the
// eliminated variable is replaced by its representative everywhere. Eliminated variables stay
// observable through `replacement`.
#pragma once
#include <vector>

#include "core/flat_system.hpp"

namespace lever {

struct AliasResult {
  std::vector<FlatEquation> equations;       // what remains, with aliases substituted
  std::vector<ExprId> replacement;           // per variable: its expression in kept variables (itself if kept)
  std::vector<bool> eliminated;              // per variable
  std::size_t removed = 0;                   // number of variables eliminated
};

// Derivative variables and variables whose derivative is used are only ever kept: an alias never
// removes a state or its derivative (index reduction handles constraints on states).
AliasResult eliminate_aliases(FlatSystem& sys);

}  // namespace lever
