#include "diagnose/replay.hpp"

#include <cstdio>
#include <filesystem>

#include "diagnose/baseline.hpp"
#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

Replay replay_of(const SimulatedRecording& run, const std::vector<StartOverride>& inferred) {
  const Baseline b = run_baseline(run);
  Replay r;
  r.recording = run.path;
  r.full_path = std::filesystem::absolute(run.path).lexically_normal().string();
  r.driven = run.driven;
  r.started = run.started;
  r.inferred = inferred;
  for (const RecordingColumn& c : run.recording.context) r.context.push_back(c.name);
  r.recorded_shafts = run.recorded_shafts;
  if (b.battery_energy_error_pct) {
    r.recorded_energy_J = b.measured_energy;
    r.simulated_energy_J = b.model_energy;
    r.energy_error_pct = b.battery_energy_error_pct;
  }
  return r;
}

Replay replay_recording(const std::string& model_path, const std::string& recording_path, const std::string& map_path) {
  const RecordingSet set(model_path, {recording_path}, map_path);
  return replay_of(set.simulate().front(), set.inferred_starts().front());
}

std::string describe_start(const StartOverride& s) {
  char text[160];
  std::snprintf(text, sizeof text, "%s.%s = %.4g (from the voltage)", s.instance.c_str(), s.parameter.c_str(), s.value);
  return text;
}

std::string describe_replay(const Replay& r) {
  const auto list = [](const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
    return out.empty() ? std::string("none") : out;
  };
  std::vector<std::string> starts = r.started;
  for (const StartOverride& s : r.inferred) starts.push_back(describe_start(s));
  std::string out = "replay: " + r.full_path + "\n";
  out += "  driven by: " + list(r.driven) + "\n";
  out += "  context: " + list(r.context) + "\n";
  if (!r.recorded_shafts.empty()) out += "  shaft as recorded: " + list(r.recorded_shafts) + "\n";
  out += "  started from the recording: " + list(starts) + "\n";
  if (!r.energy_error_pct) return out + "  battery energy: n/a (needs battery.v and battery.i measured)\n";
  char line[200];
  std::snprintf(line, sizeof line, "  battery energy: recorded %.6g MJ, simulated %.6g MJ, error %+.3f %%\n",
                *r.recorded_energy_J / 1e6, *r.simulated_energy_J / 1e6, *r.energy_error_pct);
  return out + line;
}

}  // namespace lever::diagnose
