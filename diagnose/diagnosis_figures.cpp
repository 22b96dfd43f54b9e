#include "diagnose/diagnosis_figures.hpp"

#include <cmath>
#include <map>

#include "diagnose/signal_error.hpp"

namespace lever::diagnose {

HoldoutFigures figures(const std::vector<SimulatedRecording>& runs, const std::string& offset_channel, double offset) {
  HoldoutFigures f;
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> pooled;  // measured, model
  double measured_energy = 0.0, model_energy = 0.0;
  bool energy = false;
  for (const SimulatedRecording& run : runs) {
    std::vector<double> mv, mi, sv, si;
    for (std::size_t s = 0; s < run.measured.size(); ++s) {
      const std::string& name = run.measured[s];
      std::vector<double> m = run.recording.find(name)->values;
      if (name == offset_channel)
        for (double& x : m) x -= offset;
      auto& p = pooled[name];
      p.first.insert(p.first.end(), m.begin(), m.end());
      p.second.insert(p.second.end(), run.simulated[s].begin(), run.simulated[s].end());
      if (name == run.roles.battery_v()) mv = m, sv = run.simulated[s];
      if (name == run.roles.battery_i()) mi = m, si = run.simulated[s];
    }
    if (mv.empty() || mi.empty()) continue;
    std::vector<bool> present(mv.size());
    for (std::size_t k = 0; k < mv.size(); ++k) present[k] = !std::isnan(mv[k]) && !std::isnan(mi[k]);
    measured_energy += diagnose::energy(run.recording.time, mv, mi, present);
    model_energy += diagnose::energy(run.recording.time, sv, si, present);
    energy = true;
  }
  for (const auto& [name, p] : pooled) f.nrmse[name] = error_figures(p.first, p.second).nrmse;
  if (energy && model_energy != 0.0) f.energy_error_pct = 100.0 * (measured_energy - model_energy) / std::abs(model_energy);
  return f;
}

RecordingTraces traces_of(const SimulatedRecording& run, bool held_out, const std::vector<TimeWindow>& windows) {
  RecordingTraces t;
  t.file = run.path;
  t.held_out = held_out;
  t.time = run.recording.time;
  t.signals = run.measured;
  for (std::size_t s = 0; s < run.measured.size(); ++s) {
    t.measured.push_back(run.recording.find(run.measured[s])->values);
    t.before.push_back(run.simulated[s]);
  }
  t.windows = windows;
  if (auto v = run.context.find(run.roles.speed()); v != run.context.end()) t.speed = v->second;
  if (auto p = run.context.find(run.roles.battery_P()); p != run.context.end()) t.power = p->second;
  return t;
}

void set_after(RecordingTraces& t, const SimulatedRecording& run, const std::string& offset_channel, double offset) {
  t.after.clear();
  for (std::size_t s = 0; s < run.measured.size(); ++s) {
    std::vector<double> y = run.simulated[s];
    if (run.measured[s] == offset_channel)
      for (double& x : y) x += offset;  // the revised model reads the channel through its offset
    t.after.push_back(std::move(y));
  }
}

}  // namespace lever::diagnose
