// Fitting a new effect together with the effects found before it (lever diagnose's later rounds):
// inserted one after another, the first effect found absorbs part of the next (a heater takes
// some of a hill's climb) and leaves it too little evidence. So in a later round each candidate
// is fitted jointly with the earlier effects, whose parameters start at their fitted values and
// stay free within their physical ranges.
#pragma once
#include <vector>

#include "diagnose/candidates.hpp"

namespace lever::diagnose {

// An effect as found: its template and its fitted values.
struct FittedEffect {
  Candidate candidate;
  std::vector<double> values;
};

// All the earlier effects' edits at their values, one after another.
EffectEdit inserted_edit(const std::vector<FittedEffect>& earlier);

// `c`'s parameters first, then each earlier effect's (their `none` is their fitted value, so
// that the joint candidate at its start is the model with the earlier effects in; no prior: the
// data chose them). The edit inserts the earlier effects and then `c`; `c`'s own first parameter
// is always fitted; materiality is judged on `c`'s own values. `c` without an edit (a sensor
// offset) is returned as it is: it corrects a measurement of the model with the earlier effects in.
Candidate refitting_earlier(const Candidate& c, const std::vector<FittedEffect>& earlier);

// The values of the earlier effect k (0-based) inside a joint candidate's values.
std::vector<double> earlier_values(const Candidate& c, const std::vector<FittedEffect>& earlier, std::size_t k,
                                   const std::vector<double>& joint);

}  // namespace lever::diagnose
