#include "diagnose/model_roles.hpp"

#include <algorithm>

namespace lever::diagnose {

ModelRoles model_roles(const Model& model) {
  ModelRoles roles;
  bool battery = false, body = false;
  for (const InstanceDecl& i : model.netlist.components) {
    if (i.type == "BatteryPack" && !battery) roles.battery = i.name, battery = true;
    if (i.type == "VehicleBody" && !body) roles.body = i.name, body = true;
  }
  return roles;
}

std::vector<std::string> context_signals(const Model& model, const ModelRoles& roles) {
  std::vector<std::string> names{roles.speed(), roles.battery_P(), roles.battery_v(), roles.battery_T()};
  for (VarId v : model.observable_variables()) {
    const FlatVariable& var = model.system.variables[v];
    // an instance's own variable (inst.P_loss), not a port's (inst.p.v) nor a nested part's
    if (var.unit != "W" || std::count(var.name.begin(), var.name.end(), '.') != 1) continue;
    if (std::find(names.begin(), names.end(), var.name) == names.end()) names.push_back(var.name);
  }
  return names;
}

}  // namespace lever::diagnose
