// Drawing a case's concealed effect and each recording's initial state, from the seed.
#pragma once
#include <random>
#include <string>

#include "bench/concealed/concealed.hpp"

namespace lever::concealed {

struct Effect {
  Truth truth;
  std::string netlist;  // TOML added to the truth variant: instances, parameter changes, nets
  double offset = 0;    // sensor_offset: added to the truth.channel column of the recordings
};

// Throws std::runtime_error for an unknown name.
Effect draw_effect(const std::string& name, std::mt19937& rng);

struct Conditions {
  double soc = 0.9;
  double temperature = 298.15;  // T_start = T_amb [K]: a soaked pack
};

// Recording `index` of the case (fitting recordings first), for the drawn effect.
Conditions draw_conditions(const Truth& truth, std::size_t index, std::mt19937& rng);

}  // namespace lever::concealed
