// A recording that measures a pack's voltage but not its SOC still says where the SOC started:
// the open-circuit voltage is a steep function of it. Without this the model would start at the
// netlist's SOC, and the voltage offset of a different start would pass for a sensor offset or a
// capacity error (docs/diagnose.md, "Inputs and measurements").
#pragma once
#include <string>
#include <vector>

#include "diagnose/recording.hpp"

namespace lever::diagnose {

struct StartOverride {
  std::string instance, parameter;
  double value = 0.0;
};

// For each top-level instance with a `SOC_start` parameter whose `.v` the recording measures and
// whose `.SOC` it does not: SOC_start such that the simulated `.v` matches the measured one on
// average over the recording's first 30 s (secant iterations by simulating those 30 s), when the
// netlist's start leaves a mean residual above 0.05 % of the voltage there and the search finds
// a better one. Empty when there is nothing to infer.
std::vector<StartOverride> soc_start_from_voltage(const std::string& model_path, const Recording& recording);

}  // namespace lever::diagnose
