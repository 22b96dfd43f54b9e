// A truth simulation written as a recording (docs/diagnose.md, "Recording format") with the errors
// of real measurements: white noise, a slow AR(1) drift, quantization and missing samples.
#pragma once
#include <random>
#include <string>
#include <vector>

#include "solvers/results.hpp"

namespace lever::concealed {

// The model signals a recording of the channel set (channel_set_names()) needs: the drive input,
// then the measured ones. Throws std::runtime_error for an unknown set.
std::vector<std::string> recording_signals(const std::string& set);

struct SensorOffset {
  std::string channel;  // "" for none
  double offset = 0;    // SI
};

// Writes the channels of `set` from `results` (holding recording_signals(set)) to path; returns the
// battery energy [J] of the written battery.v and battery.i, as diagnose integrates it.
double write_recording(const Results& results, const std::string& path, const std::string& set,
                       const SensorOffset& offset, std::mt19937& rng);

}  // namespace lever::concealed
