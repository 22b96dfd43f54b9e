// Drawing a case's concealed effect and each recording's initial state, from the seed.
#pragma once
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/concealed/concealed.hpp"

namespace lever::concealed {

struct Effect {
  Truth truth;
  std::string netlist;       // TOML added to the truth variant: instances, parameter changes, nets
  double offset = 0;         // sensor_offset: added to the truth.channel column of the recordings
  std::string power_signal;  // the effect's own power in the truth [W] ("": a parameter change)
  std::string energy_signal;  // its integral as the solver keeps it [J], where the component has one
};

// How a kind's size is drawn: log-uniform over [lo, hi], in the size's own unit; a size is a
// magnitude (the sign, where there is one, is drawn apart). The ranges and why (the energy each
// end moves) are in bench/concealed/README.md.
struct SizeRange {
  std::string name;  // "P [W]", "tau at 400 rad/s [N*m]", ...
  double lo = 0, hi = 0;
  bool grows = true;  // false: a smaller size is the stronger effect (a power cap)
};

// Throws std::runtime_error for an unknown kind.
const SizeRange& size_range(const std::string& kind);

// Throws std::runtime_error for an unknown kind. `size` (in the kind's size unit) replaces the
// drawn one when given: a test's effect of a known strength.
Effect draw_effect(const std::string& kind, std::mt19937& rng, std::optional<double> size = std::nullopt);

struct Conditions {
  double soc = 0.9;
  double temperature = 298.15;  // T_start = T_amb [K]: a soaked pack
};

// Recording `index` of the case (fitting recordings first), for the drawn effect.
Conditions draw_conditions(const Truth& truth, std::size_t index, std::mt19937& rng);

// log-uniform on [lo, hi]
double log_uniform(std::mt19937& rng, double lo, double hi);

}  // namespace lever::concealed
