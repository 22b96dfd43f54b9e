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

std::string variant_text(const std::string& base, const std::string& body) {
  // json_string's escapes are valid in a TOML basic string.
  // the concealed effects are lever diagnose's own (libraries/effects/)
  return "[model]\nbase = " + json_string(base) + "\nlibrary = [\"effects\"]\n" + body;
}

std::string interval_text(double interval) { return "\n[settings]\ninterval = " + number_text(interval) + "\n"; }

std::string conditions_text(const Conditions& c) {
  return "\n[components.battery]\nSOC_start = " + number_text(c.soc) + "\nT_start = " + number_text(c.temperature) +
         "\nT_amb = " + number_text(c.temperature) + "\n";
}

}  // namespace lever::concealed
