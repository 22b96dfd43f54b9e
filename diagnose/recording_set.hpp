// The recordings one diagnosis fits on (or holds out), read once, and the weighted residual
// vector that every fit and gate of `lever diagnose` compares: measured - simulated over each
// channel's sigma, for every present sample of every measured channel of every recording.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "diagnose/recording.hpp"
#include "diagnose/recording_defects.hpp"
#include "diagnose/effect_edit.hpp"
#include "diagnose/log_map.hpp"
#include "diagnose/simulated_recording.hpp"
#include "diagnose/start_from_voltage.hpp"

namespace lever::diagnose {

struct Residuals {
  std::vector<double> r;         // weighted; one element per present sample, in (recording, channel, time) order
  std::vector<int> channel;      // index into `channels`
  std::vector<int> recording;
  std::vector<std::string> channels;  // names, in first-seen order

  double rss() const;
  std::vector<double> rss_by_channel() const;
  std::vector<double> rss_by_recording(int recordings) const;
};

// A recording as a diagnosis compares it: read (through the column map `map` when given), its
// defects found in the samples as written and set missing (recording_defects.hpp), then its
// `lowpass` columns filtered, the filter passing over the missing samples: a spike or a filled
// stretch would otherwise be smeared into its neighbours, and hidden from the defect rules.
Recording read_checked_recording(const std::string& path, const LogMap* map, std::vector<RecordingDefect>& defects);

class RecordingSet {
 public:
  // Reads the recordings (through the column map `map_path` when given: foreign logs, log_map.hpp),
  // finds each one's recording defects and sets their samples missing (recording_defects.hpp), and
  // infers what they say of their own start (an unmeasured SOC).
  RecordingSet(std::string model_path, const std::vector<std::string>& paths, const std::string& map_path = "");

  const std::string& model_path() const { return model_path_; }
  const std::vector<Recording>& recordings() const { return recordings_; }
  bool empty() const { return recordings_.empty(); }
  // Every recording simulated with `edit` applied (one evaluation; a change meant for one
  // recording only on that one); counts evaluations.
  // `start_shift` is added to every start inferred from a recording (the SOC from the voltage):
  // the sensitivity of the residual to where a recording started, which every fit then frees.
  std::vector<SimulatedRecording> simulate(const EffectEdit& edit = {}, double start_shift = 0.0) const;
  int evaluations() const { return evaluations_; }
  // Starts inferred from each recording itself (soc_start_from_voltage), applied to every simulation.
  const std::vector<std::vector<StartOverride>>& inferred_starts() const { return starts_; }
  // The defects found in recording `recording` (an index into recordings()) and excluded from it.
  const std::vector<RecordingDefect>& defects(std::size_t recording) const { return defects_.at(recording); }

 private:
  std::string model_path_;
  std::vector<Recording> recordings_;
  std::vector<std::vector<StartOverride>> starts_;
  std::vector<std::vector<RecordingDefect>> defects_;  // per recording
  mutable int evaluations_ = 0;
  unsigned threads_ = 1;
};

// Per measured channel, the sigma its residual is divided by.
using ChannelSigma = std::map<std::string, double>;

// `offset` is subtracted from the measurement of `offset_channel` (a sensor_offset candidate).
Residuals weighted_residuals(const std::vector<SimulatedRecording>& runs, const ChannelSigma& sigma,
                             const std::string& offset_channel = "", double offset = 0.0);

// The integral of `values` over `time` (trapezoids).
double time_integral(const std::vector<double>& time, const std::vector<double>& values);

// The battery energy each run's model asks for: the integral of battery.P over the recording (0
// without one), plus, at a shaft split as recorded, the work the drive line asked beyond the
// recorded torque (P_gap): what a mechanical effect (a payload, a hill) changes there.
double simulated_battery_energy(const SimulatedRecording& run);
double simulated_battery_energy(const std::vector<SimulatedRecording>& runs);

}  // namespace lever::diagnose
