#include "diagnose/drive_from_recording.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <variant>

#include "core/error.hpp"
#include "core/units.hpp"
#include "diagnose/elevation_over_distance.hpp"
#include "diagnose/generated_value.hpp"

namespace lever::diagnose {
namespace {

constexpr const char* kCycleType = "DriveCycle";

// A unique file in the temporary directory (several recordings may be open in one process).
std::string temporary_table_path(const std::string& instance) {
  static std::atomic<int> counter{0};
  return (std::filesystem::temp_directory_path() /
          ("lever_drive_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + instance + ".csv"))
      .string();
}

// time,value rows where the value is present: the table reads gaps as absent points.
void write_table(const std::string& path, const std::vector<double>& time, const std::vector<double>& values) {
  std::ofstream out(path);
  out << "time,value\n";
  char buffer[64];
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (std::isnan(values[k])) continue;
    std::snprintf(buffer, sizeof buffer, "%.17g,%.17g\n", time[k], values[k]);
    out << buffer;
  }
  if (!out) throw InputError("cannot write the drive table '" + path + "'");
}

}  // namespace

RecordingDrive::~RecordingDrive() {
  std::error_code ignored;
  for (const std::string& f : files_) std::filesystem::remove(f, ignored);
}

void RecordingDrive::point_at_table(InstanceDecl& instance, const RecordingColumn& column, const std::string& where) {
  const std::string path = temporary_table_path(instance.name);
  files_.push_back(path);
  write_table(path, recording_.time, column.values);
  instance.parameters["file"] = generated_value(std::filesystem::absolute(path).string(), where);
}

void RecordingDrive::drive_inputs(Netlist& netlist, const Library& library) {
  for (InstanceDecl& instance : netlist.components) {
    if (instance.type != kCycleType) continue;
    const ComponentType* type = library.find(instance.type);
    if (!type) continue;
    for (const PortDecl& port : type->ports) {
      if (port.domain != "output") continue;
      const std::string name = instance.name + "." + port.name;
      const RecordingColumn* column = recording_.find(name);
      if (!column) continue;
      const std::string where = recording_.file + " column " + name;
      point_at_table(instance, *column, where);
      instance.parameters["time_column"] = generated_value("time", where);
      instance.parameters["speed_column"] = generated_value("value", where);
      driven_.insert(name);
    }
  }
}

namespace {

using WrittenParameter = std::variant<double, std::string, bool>;

// The value a parameter has on this instance: its own, else the type's default (null if neither).
const WrittenParameter* written_parameter(const InstanceDecl& instance, const ComponentType& type, const std::string& name) {
  if (auto it = instance.parameters.find(name); it != instance.parameters.end()) return &it->second.value;
  if (const ParameterDecl* p = type.find_parameter(name); p && p->default_value) return &p->default_value->value;
  return nullptr;
}

// That value as text ("" when it is none).
std::string text_parameter(const InstanceDecl& instance, const ComponentType& type, const std::string& name) {
  const WrittenParameter* v = written_parameter(instance, type, name);
  const auto* text = v ? std::get_if<std::string>(v) : nullptr;
  return text ? *text : "";
}

// That value as a number in SI (a number, or a quantity such as "100 m"); NaN when it is neither.
double number_parameter(const InstanceDecl& instance, const ComponentType& type, const std::string& name) {
  const WrittenParameter* v = written_parameter(instance, type, name);
  if (!v) return std::nan("");
  if (const auto* x = std::get_if<double>(v)) return *x;
  if (const auto* text = std::get_if<std::string>(v); text && looks_like_quantity(*text)) return parse_quantity(*text).value_si;
  return std::nan("");
}

}  // namespace

const RecordingColumn* RecordingDrive::driven_speed() const {
  const Dimension speed = parse_unit("m/s").dim;
  for (const std::string& name : driven_)
    if (const RecordingColumn* c = recording_.find(name); c && c->unit.dim == speed) return c;
  return nullptr;
}

void RecordingDrive::bind_context(Netlist& netlist, const Library& library) {
  for (InstanceDecl& instance : netlist.components) {
    const ComponentType* type = library.find(instance.type);
    if (!type || !type->find_parameter("channel") || !type->find_parameter("file")) continue;
    const std::string channel = text_parameter(instance, *type, "channel");
    const RecordingColumn* column = recording_.find_context(channel);
    std::string where = recording_.file + " context channel " + channel;
    if (!column && (column = recording_.find(channel))) where = recording_.file + " column " + channel;
    if (!column) continue;
    // an elevation read over the distance driven (ElevationGrade): needs the speed that drives the model
    const double step = number_parameter(instance, *type, "distance_step");  // NaN where the type has none
    const RecordingColumn* speed = step > 0.0 ? driven_speed() : nullptr;
    if (speed) {
      RecordingColumn over_distance = *column;
      over_distance.values = elevation_over_distance(recording_.time, speed->values, column->values, step);
      point_at_table(instance, over_distance, where + ", over the distance driven");
    } else {
      point_at_table(instance, *column, where);
    }
    if (type->find_parameter("present_file")) {
      RecordingColumn present = *column;
      for (double& x : present.values) x = std::isnan(x) ? 0.0 : 1.0;
      const std::string path = temporary_table_path(instance.name + "_present");
      files_.push_back(path);
      write_table(path, recording_.time, present.values);
      instance.parameters["present_file"] = generated_value(std::filesystem::absolute(path).string(), where);
    }
    if (type->find_parameter("bound")) instance.parameters["bound"] = generated_value(1.0, where);
  }
}

void RecordingDrive::stop_at_end(Netlist& netlist) const {
  if (!(recording_.time.back() > netlist.settings.start_time))
    throw InputError("the recording ends at or before the model's start time", SourceLoc{recording_.file, 0, 0});
  netlist.settings.stop_time = recording_.time.back();
}

void RecordingDrive::apply(Netlist& netlist, const Library& library) {
  drive_inputs(netlist, library);
  stop_at_end(netlist);
  // Output as often as the recording samples: interpolating a 1 s grid to 10 Hz samples leaves a
  // residual of its own wherever the current changes fast (a launch, a brake).
  std::vector<double> steps;
  for (std::size_t k = 1; k < recording_.time.size(); ++k) steps.push_back(recording_.time[k] - recording_.time[k - 1]);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double typical = steps[steps.size() / 2];
  if (netlist.settings.interval <= 0 || typical < netlist.settings.interval) netlist.settings.interval = typical;
}

}  // namespace lever::diagnose
