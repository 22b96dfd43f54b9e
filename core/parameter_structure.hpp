// Which declared parameters the structure of the model depends on, and folding those in.
//
// A free parameter stays a tape input unless its value shapes the structure: it chooses a branch
// (if p > 0 then ...), or its value removes a term or changes how an unknown appears
// (J*der(w) with J = 0). Those, and the parameters read as numbers while flattening (start
// values), are structural: folded in as constants, so the structural analysis sees exactly the
// equations the values give, and every tunable parameter it meets is nonzero.
#pragma once
#include "core/flat_system.hpp"

namespace lever {

// A coefficient the structural analysis may divide by: a nonzero constant, or an expression of
// tunable parameters alone that is nonzero at their present values.
bool known_nonzero(const FlatSystem& sys, ExprId coefficient);

// Marks structural the free parameters whose values shape an equation's structure, replaces
// every structural parameter by its value in the equations, and settles the derived parameters'
// status from the parameters they read.
void fold_structural_parameters(FlatSystem& sys);

}  // namespace lever
