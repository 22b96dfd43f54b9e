// The output times of a run, and the checks that keep a run's options from asking for the
// impossible: a non-finite time or tolerance, or an output grid too large to hold in memory.
#pragma once
#include <cstddef>
#include <vector>

#include "solvers/simulator.hpp"

namespace lever {

// More output values than this (rows x signals, 2 GiB of doubles) is refused before a run.
inline constexpr double kMaxOutputValues = 268435456.0;

// Throws InputError when an option is non-finite or out of range (stop <= start, rtol <= 0,
// interval or atol < 0), or when the output grid of `signals` signals would exceed kMaxOutputValues.
void check_simulation_options(const SimulationOptions& options, std::size_t signals);

// start, start + interval, ..., and stop itself; interval 0 means (stop - start) / 500.
std::vector<double> output_times(const SimulationOptions& options);

}  // namespace lever
