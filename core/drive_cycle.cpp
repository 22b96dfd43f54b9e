#include "core/drive_cycle.hpp"

#include <filesystem>

#include "core/name_list.hpp"
#include "core/table.hpp"

namespace lever {
namespace {

constexpr const char* kCycleType = "DriveCycle";

// A text parameter as the instance writes it, else its type's default.
std::string text_parameter(const InstanceDecl& instance, const Library& library, const std::string& name,
                           const std::string& fallback) {
  if (auto it = instance.parameters.find(name); it != instance.parameters.end())
    if (const auto* text = std::get_if<std::string>(&it->second.value)) return *text;
  if (const ComponentType* type = library.find(instance.type))
    if (const ParameterDecl* p = type->find_parameter(name); p && p->default_value)
      if (const auto* text = std::get_if<std::string>(&p->default_value->value)) return *text;
  return fallback;
}

// The first of the netlist's directory and its bases' (a variant chain) that has cycles/NAME.csv;
// the netlist's own when none has (the error then names that place).
std::string standard_cycle_dir(const Netlist& netlist, const std::string& cycle) {
  namespace fs = std::filesystem;
  std::vector<std::string> dirs{netlist.base_dir};
  for (const VariantEdit& v : netlist.variant_of)
    dirs.push_back((fs::path(v.file).parent_path() / v.base).parent_path().string());
  for (const std::string& d : dirs)
    if (fs::exists(fs::path(d) / "cycles" / (cycle + ".csv"))) return d;
  return netlist.base_dir;
}

}  // namespace

bool is_standard_cycle(const std::string& name) { return name == "udds" || name == "hwfet" || name == "us06"; }

void use_drive_cycle(Netlist& netlist, const Library& library, const std::string& cycle) {
  std::vector<InstanceDecl*> cycles;
  for (InstanceDecl& instance : netlist.components)
    if (instance.type == kCycleType) cycles.push_back(&instance);
  if (cycles.size() != 1) {
    std::vector<std::string> names;
    for (const InstanceDecl* c : cycles) names.push_back(c->name);
    throw InputError(cycles.empty() ? "--cycle: the netlist has no DriveCycle instance"
                                    : "--cycle: the netlist has several DriveCycle instances (" + name_list(names) +
                                          "); set the file of one with --set NAME.file=...",
                     SourceLoc{netlist.file, 0, 0});
  }
  InstanceDecl& instance = *cycles.front();

  // A standard name is relative to the netlist (models/cycles/udds.csv for models/volt_ev.toml),
  // or to a base it is a variant of (a revised model written elsewhere by lever diagnose); a
  // file name relative to where lever runs, as for --set.
  WrittenValue file;
  file.where = SourceLoc{"--cycle " + cycle, 0, 0};
  file.base_dir = is_standard_cycle(cycle) ? standard_cycle_dir(netlist, cycle) : ".";
  file.value = is_standard_cycle(cycle) ? "cycles/" + cycle + ".csv" : cycle;
  std::filesystem::path path(std::get<std::string>(file.value));
  if (path.is_relative()) path = std::filesystem::path(file.base_dir) / path;

  const std::string time_column = text_parameter(instance, library, "time_column", "cycSecs");
  double last_time = 0.0;
  try {
    last_time = Table1D::from_csv(path.string(), time_column, time_column).xs().back();
  } catch (const InputError& e) {
    throw InputError("--cycle " + cycle + ": cannot read the drive cycle: " + std::string(e.what()),
                     e.where().file.empty() ? SourceLoc{path.string(), 0, 0} : e.where());
  }
  if (!(last_time > netlist.settings.start_time))
    throw InputError("--cycle: the drive cycle '" + path.string() + "' ends at or before the start time",
                     SourceLoc{path.string(), 0, 0});
  instance.parameters["file"] = file;
  netlist.settings.stop_time = last_time;
}

}  // namespace lever
