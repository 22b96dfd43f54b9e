// Where a recording started, when only its voltage says so (soc_start_from_voltage), is no more
// known than what the model left out: inferred once with the model as written, a load drawing
// from the start reads as a lower SOC, and the start then absorbs the load (a 233 W load was
// fitted at 1.4 W; with the SOC recorded, at 237 W). So the inferred start is a level free in
// every fit, judged and held out alike: one linear column per recording that has one.
#pragma once
#include <vector>

#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

inline constexpr double kStartStep = 0.01;   // SOC step of the column
inline constexpr double kStartRange = 0.05;  // the start is free within this of where the voltage put it

// Per recording of `set` with an inferred start, the column d(residual)/d(start step) over the
// whole residual vector `at` (zero outside that recording), from one evaluation of `set` with
// `edit` and every inferred start moved by kStartStep. Empty when no recording has an inferred
// start, or the solver cannot run the moved starts.
std::vector<std::vector<double>> start_columns(const RecordingSet& set, const EffectEdit& edit, const Residuals& at,
                                               const ChannelSigma& sigma);

}  // namespace lever::diagnose
