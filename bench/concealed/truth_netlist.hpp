// The text of the truth netlists: variants of models/volt_ev.toml.
#pragma once
#include <string>

#include "bench/concealed/effects.hpp"

namespace lever::concealed {

std::string base_model_path();  // models/volt_ev.toml, absolute
// A cycle name (udds, hwfet, us06: models/cycles/) or a CSV path, made absolute.
std::string cycle_file(const std::string& cycle);

// The equation components of the out-of-library truths (bench/concealed/truth_components.toml).
std::string truth_components_path();

// `[model] base = ...` (and `library = [...]` when given) then `body`.
std::string variant_text(const std::string& base, const std::string& body, const std::string& library = "");
std::string interval_text(double interval);      // [settings] interval, and rtol 1e-6
std::string conditions_text(const Conditions&);  // [components.battery] SOC_start, T_start, T_amb

}  // namespace lever::concealed
