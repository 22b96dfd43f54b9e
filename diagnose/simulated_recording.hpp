// A recording and the model driven by it, simulated once and sampled at the recording's times:
// what the baseline and the mismatch search both compare.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "diagnose/model_roles.hpp"
#include "diagnose/recording.hpp"

namespace lever::diagnose {

struct SimulatedRecording {
  std::string path;                             // the recording file as given
  Recording recording;
  std::vector<std::string> driven;              // columns that drove model inputs
  std::vector<std::string> measured;            // every other column, in file order
  std::vector<std::vector<double>> simulated;   // per measured column, the model at the recording's times
  std::map<std::string, std::vector<double>> context;  // model signals asked for beside them, when the model has them
  std::shared_ptr<const Model> model;           // its structure: where a mismatch sits (mismatch_component)
  std::vector<std::string> started;             // start parameters taken from the recording (start_from_recording)
  ModelRoles roles;                             // the pack and the body, by type
  std::vector<std::string> recorded_shafts;     // RecordedShaftTorque instances (shaft_from_recording.hpp)
};

// Reads the recording, loads the netlist driven by it, simulates to the recording's end and samples
// the measured columns and the context (context_signals: the body's speed, the pack's power,
// voltage and temperature, every instance's power variables, which mismatch_component compares
// a residual with). Bad recordings and netlists: InputError; solver failure: SolverError.
// The recording's measured states start the model (start_from_recording), its relative tolerance
// is at most 1e-5 (finite differences of simulations need it). `edit` changes the
// netlist further before it is built (a candidate effect of diagnose, inserted). A machine whose
// torque the recording measures is then split at its shaft (shaft_from_recording.hpp): its
// measured torque is compared with the torque the model asked for.
SimulatedRecording simulate_recording(const std::string& model_path, const std::string& recording_path);
SimulatedRecording simulate_recording(const std::string& model_path, const Recording& recording,
                                      const NetlistEdit& edit = {});

}  // namespace lever::diagnose
