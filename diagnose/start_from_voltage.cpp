#include "diagnose/start_from_voltage.hpp"

#include <algorithm>
#include <cmath>

#include "diagnose/candidates.hpp"
#include "diagnose/generated_value.hpp"
#include "diagnose/simulated_recording.hpp"

namespace lever::diagnose {
namespace {

constexpr double kWindow = 30.0;       // [s] long enough to average the noise, short enough that
                                       // what the model may have left out has not built up yet
constexpr double kRunOn = 10.0;        // [s] simulated past the window
constexpr double kSocStep = 0.05;      // first secant step
// Mean residual, as a fraction of the mean voltage, below which the netlist's start stands: 0.05 %
// (0.2 V on a 400 V pack, 0.3 % of SOC on the Volt's OCV slope) is within the solver's scatter.
constexpr double kVoltageTolerance = 5e-4;
constexpr int kIterations = 6;

// The recording's first seconds, simulated 10 s past the window: the drive table's end (its
// smooth interpolation, the driver's feedforward of its slope) must not fall inside the window.
Recording first_seconds(const Recording& r) {
  Recording out = r;
  std::size_t n = 0;
  while (n < r.time.size() && r.time[n] - r.time[0] <= kWindow + kRunOn) ++n;
  n = std::max<std::size_t>(n, 2);
  out.time.resize(n);
  for (RecordingColumn& c : out.columns) c.values.resize(n);
  for (RecordingColumn& c : out.context) c.values.resize(n);
  return out;
}

// Mean measured - simulated of `column` over the window with `instance`.SOC_start = soc (NaN: as written).
double mean_residual(const std::string& model_path, const Recording& window, const std::string& instance,
                     const std::string& column, double soc, std::shared_ptr<const Model>* model = nullptr) {
  const SimulatedRecording run = simulate_recording(model_path, window, [&](Netlist& n, const Library&) {
    if (std::isnan(soc)) return;
    for (InstanceDecl& i : n.components)
      if (i.name == instance) i.parameters["SOC_start"] = generated_value(soc, window.file + ": SOC from the voltage");
  });
  if (model) *model = run.model;
  const std::vector<double>& m = window.find(column)->values;
  // a column named like a voltage that is no measurement (body.v, driven as the speed) says nothing
  const auto at = std::find(run.measured.begin(), run.measured.end(), column);
  if (at == run.measured.end()) return 0.0;
  const std::size_t s = static_cast<std::size_t>(at - run.measured.begin());
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < m.size() && window.time[k] - window.time[0] <= kWindow; ++k)
    if (!std::isnan(m[k])) sum += m[k] - run.simulated[s][k], ++count;
  return count ? sum / count : 0.0;
}

}  // namespace

std::vector<StartOverride> soc_start_from_voltage(const std::string& model_path, const Recording& recording) {
  std::vector<std::string> instances;
  for (const RecordingColumn& c : recording.columns) {
    const std::string suffix = ".v";
    if (c.name.size() <= suffix.size() || c.name.compare(c.name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string instance = c.name.substr(0, c.name.size() - suffix.size());
    if (instance.find('.') == std::string::npos && !recording.find(instance + ".SOC")) instances.push_back(instance);
  }
  if (instances.empty()) return {};
  const Recording window = first_seconds(recording);
  std::vector<StartOverride> out;
  std::shared_ptr<const Model> model;
  for (const std::string& instance : instances) {
    const std::string column = instance + ".v";
    double r0 = mean_residual(model_path, window, instance, column, NAN, &model);
    double level = 0.0;
    int count = 0;
    const std::vector<double>& measured = window.find(column)->values;
    for (std::size_t k = 0; k < measured.size() && window.time[k] - window.time[0] <= kWindow; ++k)
      if (!std::isnan(measured[k])) level += std::abs(measured[k]), ++count;
    const double tolerance = kVoltageTolerance * (count ? level / count : 1.0);
    const InstanceDecl* decl = nullptr;
    for (const InstanceDecl& i : model->netlist.components)
      if (i.name == instance) decl = &i;
    const ComponentType* type = decl ? model->library.find(decl->type) : nullptr;
    if (!type || !type->find_parameter("SOC_start")) continue;
    double s0 = instance_parameter(*model, instance, "SOC_start");
    if (std::abs(r0) <= tolerance) continue;
    const double r_nominal = r0, s_nominal = s0;
    // the open-circuit voltage rises with SOC: a measurement above the model wants more
    double s1 = std::clamp(s0 + (r0 > 0 ? kSocStep : -kSocStep), 0.0, 1.0);
    double r1 = mean_residual(model_path, window, instance, column, s1);
    for (int it = 0; it < kIterations && std::abs(r1) > tolerance && r1 != r0; ++it) {
      const double s2 = std::clamp(s1 - r1 * (s1 - s0) / (r1 - r0), 0.0, 1.0);
      s0 = s1, r0 = r1, s1 = s2;
      r1 = mean_residual(model_path, window, instance, column, s1);
    }
    if (std::abs(r1) < std::abs(r_nominal) && s1 != s_nominal) out.push_back({instance, "SOC_start", s1});
  }
  return out;
}

}  // namespace lever::diagnose
