// A recorded elevation as the road's: a function of the distance driven, not of time. A logger
// that takes its elevation from a map interpolates it in time between sparse fixes (the i3 logs'
// does: it changes while the car stands), so der(z)/v, the grade it implies, grows without bound
// as the car slows. Read over distance in steps of some tens of metres, the grade is the road's
// mean slope over each step and the car at rest climbs nothing; the net rise is kept.
#pragma once
#include <vector>

namespace lever::diagnose {

// z~(t) = Z(s(t)): s(t) the distance driven (trapezoids of `speed` [m/s], missing samples as
// rest), Z piecewise linear through nodes every `step` metres of s and at its end, each node the
// elevation when the car first reaches it (linear in time between present samples). Missing
// elevations are bridged; none present: all missing. step <= 0: the elevation as it is.
std::vector<double> elevation_over_distance(const std::vector<double>& time, const std::vector<double>& speed,
                                            const std::vector<double>& elevation, double step);

}  // namespace lever::diagnose
