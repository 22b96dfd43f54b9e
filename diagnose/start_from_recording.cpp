#include "diagnose/start_from_recording.hpp"

#include "diagnose/generated_value.hpp"

#include <cmath>
#include <cstdio>

namespace lever::diagnose {
namespace {

// The start is the value at the first time of a straight line fitted to the samples of the first
// 10 s: one sample carries the sensor's noise into the whole run (a SOC start 4e-4 off biases a
// fitted load by 30 W on the UDDS), and the line follows a state's slow drift where a mean would
// lag it. A column with no sample in them sets nothing; one sample is taken as it is.
constexpr double kStartWindow = 10.0;  // [s]

}  // namespace

std::vector<std::string> start_from_recording(const Recording& recording, Netlist& netlist, const Library& library) {
  std::vector<std::string> set;
  for (InstanceDecl& instance : netlist.components) {
    const ComponentType* type = library.find(instance.type);
    if (!type) continue;
    for (const RecordingColumn& column : recording.columns) {
      const std::string prefix = instance.name + ".";
      if (column.name.rfind(prefix, 0) != 0) continue;
      const std::string variable = column.name.substr(prefix.size());
      std::vector<std::string> parameters{variable + "_start"};
      if (variable == "T") parameters.push_back("T_amb");
      double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
      for (std::size_t k = 0; k < recording.time.size() && recording.time[k] - recording.time[0] <= kStartWindow; ++k) {
        if (std::isnan(column.values[k])) continue;
        const double t = recording.time[k] - recording.time[0], y = column.values[k];
        n += 1, st += t, sy += y, stt += t * t, sty += t * y;
      }
      if (n == 0) continue;
      const double spread = n * stt - st * st;
      const double slope = spread > 0 ? (n * sty - st * sy) / spread : 0.0;
      const double first = (sy - slope * st) / n;
      for (const std::string& p : parameters) {
        if (!type->find_parameter(p)) continue;
        instance.parameters[p] = generated_value(first, recording.file + " column " + column.name);
        char line[96];
        std::snprintf(line, sizeof line, "%s.%s = %.6g", instance.name.c_str(), p.c_str(), first);
        set.push_back(line);
      }
    }
  }
  return set;
}

}  // namespace lever::diagnose
