#include "diagnose/recording_set.hpp"

#include "diagnose/generated_value.hpp"
#include "diagnose/log_import.hpp"
#include "diagnose/lowpass.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>
#include <thread>

namespace lever::diagnose {

double Residuals::rss() const {
  double s = 0.0;
  for (double x : r) s += x * x;
  return s;
}

std::vector<double> Residuals::rss_by_channel() const {
  std::vector<double> s(channels.size(), 0.0);
  for (std::size_t k = 0; k < r.size(); ++k) s[channel[k]] += r[k] * r[k];
  return s;
}

std::vector<double> Residuals::rss_by_recording(int recordings) const {
  std::vector<double> s(recordings, 0.0);
  for (std::size_t k = 0; k < r.size(); ++k) s[recording[k]] += r[k] * r[k];
  return s;
}

Recording read_checked_recording(const std::string& path, const LogMap* map, std::vector<RecordingDefect>& defects) {
  Recording recording = map ? read_mapped_recording(path, *map) : read_recording(path);
  defects = find_defects(recording);
  exclude_defects(recording, defects);
  for (auto* columns : {&recording.columns, &recording.context})
    for (RecordingColumn& c : *columns)
      if (c.lowpass_s > 0.0) c.values = zero_phase_lowpass(recording.time, c.values, c.lowpass_s);
  return recording;
}

RecordingSet::RecordingSet(std::string model_path, const std::vector<std::string>& paths, const std::string& map_path)
    : model_path_(std::move(model_path)), threads_(std::max(1u, std::thread::hardware_concurrency())) {
  const std::optional<LogMap> map = map_path.empty() ? std::nullopt : std::optional<LogMap>(read_log_map(map_path));
  for (const std::string& p : paths) {
    // Before anything reads the recording: a defect's samples are missing for the start inferred
    // here, every fit and every figure.
    defects_.emplace_back();
    recordings_.push_back(read_checked_recording(p, map ? &*map : nullptr, defects_.back()));
    starts_.push_back(soc_start_from_voltage(model_path_, recordings_.back()));
  }
}

std::vector<SimulatedRecording> RecordingSet::simulate(const EffectEdit& edit, double start_shift) const {
  // The recordings are independent simulations: one thread each (the hardware's cores permitting).
  std::vector<std::future<SimulatedRecording>> pending;
  for (std::size_t k = 0; k < recordings_.size(); ++k)
    pending.push_back(std::async(threads_ > 1 ? std::launch::async : std::launch::deferred, [this, k, &edit, start_shift] {
      const std::vector<StartOverride>& starts = starts_[k];
      const NetlistEdit started = [&](Netlist& n, const Library&) {
        for (const StartOverride& s : starts)
          for (InstanceDecl& i : n.components)
            if (i.name == s.instance)
              i.parameters[s.parameter] = generated_value(std::clamp(s.value + start_shift, 0.0, 1.0), recordings_[k].file + ": inferred start");
        apply_effect(edit, n, recordings_[k].file);
      };
      return simulate_recording(model_path_, recordings_[k], started);
    }));
  std::vector<SimulatedRecording> runs;
  for (auto& p : pending) runs.push_back(p.get());
  ++evaluations_;
  return runs;
}

Residuals weighted_residuals(const std::vector<SimulatedRecording>& runs, const ChannelSigma& sigma,
                             const std::string& offset_channel, double offset) {
  Residuals out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const SimulatedRecording& run = runs[r];
    for (std::size_t s = 0; s < run.measured.size(); ++s) {
      const std::string& name = run.measured[s];
      const auto w = sigma.find(name);
      if (w == sigma.end()) continue;
      auto at = std::find(out.channels.begin(), out.channels.end(), name);
      if (at == out.channels.end()) at = out.channels.insert(out.channels.end(), name);
      const int c = static_cast<int>(at - out.channels.begin());
      const double shift = name == offset_channel ? offset : 0.0;
      const std::vector<double>& measured = run.recording.find(name)->values;
      for (std::size_t k = 0; k < measured.size(); ++k) {
        if (std::isnan(measured[k])) continue;
        out.r.push_back((measured[k] - shift - run.simulated[s][k]) / w->second);
        out.channel.push_back(c);
        out.recording.push_back(static_cast<int>(r));
      }
    }
  }
  return out;
}

double time_integral(const std::vector<double>& time, const std::vector<double>& values) {
  double e = 0.0;
  for (std::size_t k = 1; k < time.size(); ++k) e += 0.5 * (values[k] + values[k - 1]) * (time[k] - time[k - 1]);
  return e;
}

double simulated_battery_energy(const SimulatedRecording& run) {
  const auto p = run.context.find(run.roles.battery_P());
  double e = p == run.context.end() ? 0.0 : time_integral(run.recording.time, p->second);
  for (const std::string& shaft : run.recorded_shafts)
    if (auto gap = run.context.find(shaft + ".P_gap"); gap != run.context.end()) e += time_integral(run.recording.time, gap->second);
  return e;
}

double simulated_battery_energy(const std::vector<SimulatedRecording>& runs) {
  double e = 0.0;
  for (const SimulatedRecording& run : runs) e += simulated_battery_energy(run);
  return e;
}

}  // namespace lever::diagnose
