// Replaying a recording on a model the way `lever diagnose` compares them (docs/diagnose.md,
// "Replay"): the recording read and checked as diagnose reads it (through a column map, its
// defects excluded), its drive columns driving the model, its context channels (ambient
// temperature, elevation) bound, its measured states and the SOC its voltage implies starting
// it, a recorded machine torque driving the shaft; then the recorded against the simulated
// battery energy. Diagnose computes each recording's after figure with this very function on the
// revised netlist, so `lever simulate model_revised.toml --replay RECORDING` gives the same figure.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "diagnose/simulated_recording.hpp"
#include "diagnose/start_from_voltage.hpp"

namespace lever::diagnose {

struct Replay {
  std::string recording;                  // as given
  std::string full_path;                  // absolute
  std::vector<std::string> driven;        // columns that drove model inputs
  std::vector<std::string> started;       // "instance.parameter = value" from the recording's measured states
  std::vector<StartOverride> inferred;    // starts inferred from it (SOC from the voltage)
  std::vector<std::string> context;       // context channels it carries (bound where an instance reads them)
  std::vector<std::string> recorded_shafts;  // machines driven by their recorded torque
  std::optional<double> recorded_energy_J, simulated_energy_J;  // at the pack's terminals (battery.v and battery.i measured)
  std::optional<double> energy_error_pct;  // (recorded - simulated) / |simulated|, %
};

// The figures of a recording as already simulated (`inferred`: the starts inferred for it).
Replay replay_of(const SimulatedRecording& run, const std::vector<StartOverride>& inferred);

// Bad input: InputError; a solver failure: SolverError.
Replay replay_recording(const std::string& model_path, const std::string& recording_path, const std::string& map_path = "");

// "instance.parameter = value (from the voltage)" for an inferred start.
std::string describe_start(const StartOverride& s);

// What `lever simulate --replay` prints: the drives, the starts and the energies.
std::string describe_replay(const Replay& r);

}  // namespace lever::diagnose
