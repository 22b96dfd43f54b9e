// Which instances of a netlist play the parts diagnose reads by name: the traction pack (its
// terminal voltage, current, power and temperature: the energy error, the power-sign and
// temperature bins) and the vehicle body (its speed: the speed bins). Found by type, so a
// netlist may name them as it likes.
#pragma once
#include <string>
#include <vector>

#include "core/model.hpp"

namespace lever::diagnose {

struct ModelRoles {
  std::string battery = "battery";  // the BatteryPack instance ("battery" when there is none)
  std::string body = "body";        // the VehicleBody instance ("body" when there is none)

  std::string battery_v() const { return battery + ".v"; }
  std::string battery_i() const { return battery + ".i"; }
  std::string battery_P() const { return battery + ".P"; }
  std::string battery_T() const { return battery + ".T"; }
  std::string speed() const { return body + ".v"; }
};

// The first top-level instance of each type.
ModelRoles model_roles(const Model& model);

// What every diagnose simulation samples beside the measured columns: the roles' signals and
// every top-level instance's own power variables (unit W), the loads a mismatch may sit in.
std::vector<std::string> context_signals(const Model& model, const ModelRoles& roles);

}  // namespace lever::diagnose
