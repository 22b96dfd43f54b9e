#include "bench/concealed/truth_netlist.hpp"

#include <filesystem>

#include "core/drive_cycle.hpp"
#include "core/json_text.hpp"
#include "core/number_text.hpp"
#include "lever_paths.hpp"

namespace lever::concealed {

std::string base_model_path() { return std::string(LEVER_SOURCE_DIR) + "/models/volt_ev.toml"; }

std::string cycle_file(const std::string& cycle) {
  if (is_standard_cycle(cycle)) return std::string(LEVER_SOURCE_DIR) + "/models/cycles/" + cycle + ".csv";
  return std::filesystem::absolute(cycle).lexically_normal().string();
}

std::string truth_components_path() { return std::string(LEVER_SOURCE_DIR) + "/bench/concealed/truth_components.toml"; }

std::string variant_text(const std::string& base, const std::string& body, const std::string& library) {
  // json_string's escapes are valid in a TOML basic string.
  // the templates' own effects come from lever diagnose's library (libraries/effects/); the ones
  // outside it from the truth components beside this file
  std::string libraries = "\"effects\"";
  if (!library.empty()) libraries += ", " + json_string(library);
  return "[model]\nbase = " + json_string(base) + "\nlibrary = [" + libraries + "]\n" + body;
}

// rtol 1e-6, not the Volt's 1e-4: at 1e-4 the solver's own error is 0.06 % of a cycle's energy, a
// tenth of the smallest effects drawn, and a truth should carry no error it does not declare.
std::string interval_text(double interval) {
  return "\n[settings]\ninterval = " + number_text(interval) + "\nrtol = 1e-6\n";
}

std::string conditions_text(const Conditions& c) {
  return "\n[components.battery]\nSOC_start = " + number_text(c.soc) + "\nT_start = " + number_text(c.temperature) +
         "\nT_amb = " + number_text(c.temperature) + "\n";
}

}  // namespace lever::concealed
