#include "diagnose/shaft_from_recording.hpp"

#include <algorithm>
#include <string>
#include <variant>

#include "core/units.hpp"
#include "core/library.hpp"
#include "diagnose/generated_value.hpp"

namespace lever::diagnose {
namespace {

// With a shaft as recorded the machine runs at the model's speed, so the model's driver must
// follow the recorded speed closely: its lag (a payload's feedforward error, say) would reach the
// pack as power. Ten times the gains at the same damping (Kp x 10, Ki x 100) take a 200 kg
// payload's lag on the UDDS from 0.3 % of the battery energy to under 0.01 %.
constexpr double kTrackingGain = 10.0;
const std::string kDriverType = "Driver";

// `factor` times a parameter as written (a number, or an expression text), or times the type's default.
void scale_parameter(InstanceDecl& instance, const Library& library, const std::string& name, double factor,
                     const std::string& where) {
  auto it = instance.parameters.find(name);
  if (it == instance.parameters.end()) {
    const ComponentType* type = library.find(instance.type);
    const ParameterDecl* p = type ? type->find_parameter(name) : nullptr;
    if (!p || !p->default_value) return;
    it = instance.parameters.emplace(name, *p->default_value).first;
  }
  WrittenValue& w = it->second;
  if (const double* x = std::get_if<double>(&w.value)) w.value = *x * factor;
  else if (const std::string* text = std::get_if<std::string>(&w.value))
    w.value = looks_like_quantity(*text) ? std::variant<double, std::string, bool>(factor * parse_quantity(*text).value_si)
                                         : std::to_string(factor) + "*(" + *text + ")";
  w.where = SourceLoc{where, 0, 0};
}

ConnectionDecl* connection_with(Netlist& netlist, const std::string& end) {
  for (ConnectionDecl& c : netlist.connections)
    for (const PortRefDecl& p : c.ends)
      if (p.path == end) return &c;
  return nullptr;
}

}  // namespace

std::map<std::string, std::string> shaft_from_recording(Netlist& netlist, const Library& library, const Recording& recording) {
  std::map<std::string, std::string> compared_as;
  std::vector<std::string> machines;
  for (const InstanceDecl& i : netlist.components)
    if (const RecordingColumn* tau = recording.find(i.name + ".tau"); i.type == kMachineType && tau && tau->drives_shaft)
      machines.push_back(i.name);
  for (const std::string& m : machines) {
    ConnectionDecl* command = connection_with(netlist, m + ".tau_cmd");
    ConnectionDecl* shaft = connection_with(netlist, m + ".flange");
    if (!command || !shaft) continue;  // a machine commanded by a parameter, or on no shaft: left as written
    const std::string split = m + "_recorded_shaft";
    const std::string where = recording.file + ": the shaft of " + m + " as recorded";
    InstanceDecl instance;
    instance.name = split;
    instance.type = kShaftType;
    instance.where = command->where;
    instance.parameters["channel"] = generated_value(m + ".tau", where);
    netlist.components.push_back(instance);
    use_library(netlist, "effects");  // RecordedShaftTorque
    // the controller's command goes to the split; the machine reads the recorded torque from it
    for (PortRefDecl& p : command->ends)
      if (p.path == m + ".tau_cmd") p.path = split + ".cmd";
    shaft->ends.push_back({split + ".flange", shaft->where});
    netlist.connections.push_back({split, {{split + ".y", command->where}, {m + ".tau_cmd", command->where}}, command->where});
    compared_as[m + ".tau"] = split + ".tau_asked";
  }
  if (!compared_as.empty())
    for (InstanceDecl& i : netlist.components)
      if (i.type == kDriverType) {
        const std::string where = recording.file + ": " + i.name + " following the recorded speed closely (a shaft as recorded)";
        scale_parameter(i, library, "Kp", kTrackingGain, where);
        scale_parameter(i, library, "Ki", kTrackingGain * kTrackingGain, where);
      }
  return compared_as;
}

}  // namespace lever::diagnose
