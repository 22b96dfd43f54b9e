// The baseline of `lever diagnose`: the model as written, driven by a recording, against what
// the recording measured.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "diagnose/signal_error.hpp"
#include "diagnose/simulated_recording.hpp"

namespace lever::diagnose {

struct SignalBaseline {
  std::string name;
  ErrorFigures figures;
};

struct Baseline {
  std::string recording;                 // the file as given
  std::vector<std::string> driven;       // columns that drove model inputs
  std::vector<std::string> started;      // "instance.parameter = value" the recording set (its start)
  std::vector<SignalBaseline> signals;   // every measured column, in file order
  // (measured - model) / |model| of the integral of v*i at the pack's terminals (ModelRoles:
  // battery.v and battery.i in the Volt), in %; only when both are measured.
  std::optional<double> battery_energy_error_pct;
  double measured_energy = 0.0, model_energy = 0.0;  // [J], when the error is given
};

// The baseline of a simulated recording; the second form simulates it first (simulate_recording).
Baseline run_baseline(const SimulatedRecording& run);
Baseline run_baseline(const std::string& model_path, const std::string& recording_path);

}  // namespace lever::diagnose
