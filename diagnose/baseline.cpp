#include "diagnose/baseline.hpp"

#include <cmath>

#include "diagnose/recording.hpp"

namespace lever::diagnose {
namespace {

// Energy error when both battery.v and battery.i are measured: over the samples where both are.
void energy_error(const Recording& rec, const ModelRoles& roles, const std::vector<std::string>& names,
                  const std::vector<std::vector<double>>& model, Baseline& out) {
  const RecordingColumn* v = rec.find(roles.battery_v());
  const RecordingColumn* i = rec.find(roles.battery_i());
  if (!v || !i) return;
  std::size_t mv = 0, mi = 0;
  for (std::size_t s = 0; s < names.size(); ++s) {
    if (names[s] == roles.battery_v()) mv = s;
    if (names[s] == roles.battery_i()) mi = s;
  }
  std::vector<bool> present(rec.time.size());
  for (std::size_t k = 0; k < present.size(); ++k) present[k] = !std::isnan(v->values[k]) && !std::isnan(i->values[k]);
  out.measured_energy = energy(rec.time, v->values, i->values, present);
  out.model_energy = energy(rec.time, model[mv], model[mi], present);
  if (out.model_energy != 0.0)
    out.battery_energy_error_pct = 100.0 * (out.measured_energy - out.model_energy) / std::abs(out.model_energy);
}

}  // namespace

Baseline run_baseline(const SimulatedRecording& run) {
  Baseline out;
  out.recording = run.path;
  out.driven = run.driven;
  out.started = run.started;
  for (std::size_t s = 0; s < run.measured.size(); ++s)
    out.signals.push_back({run.measured[s], error_figures(run.recording.find(run.measured[s])->values, run.simulated[s])});
  energy_error(run.recording, run.roles, run.measured, run.simulated, out);
  return out;
}

Baseline run_baseline(const std::string& model_path, const std::string& recording_path) {
  return run_baseline(simulate_recording(model_path, recording_path));
}

}  // namespace lever::diagnose
