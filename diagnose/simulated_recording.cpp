#include "diagnose/simulated_recording.hpp"

#include <algorithm>
#include <map>

#include "core/model.hpp"
#include "diagnose/drive_from_recording.hpp"
#include "diagnose/lowpass.hpp"
#include "diagnose/shaft_from_recording.hpp"
#include "diagnose/signal_error.hpp"
#include "diagnose/start_from_recording.hpp"
#include "solvers/simulator.hpp"

namespace lever::diagnose {
namespace {

constexpr double kDiagnoseRtol = 1e-5;

// The model's column `s` at every recording time.
std::vector<double> at_times(const Results& results, std::size_t s, const std::vector<double>& times) {
  std::vector<double> y(results.rows());
  for (std::size_t k = 0; k < results.rows(); ++k) y[k] = results.at(k, s);
  std::vector<double> out;
  out.reserve(times.size());
  for (double t : times) out.push_back(interpolate(results.time, y, t));
  return out;
}

}  // namespace

SimulatedRecording simulate_recording(const std::string& model_path, const std::string& recording_path) {
  return simulate_recording(model_path, read_recording(recording_path));
}

SimulatedRecording simulate_recording(const std::string& model_path, const Recording& recording,
                                      const NetlistEdit& edit) {
  SimulatedRecording out;
  out.path = recording.file;
  out.recording = recording;
  const Recording& rec = out.recording;
  RecordingDrive drive(rec);
  std::map<std::string, std::string> compared_as;  // measured column -> the variable it is compared with
  auto model = load_model(model_path, {}, [&](Netlist& n, const Library& l) {
    drive.apply(n, l);
    // Fits difference simulations: at the Volt's 1e-4 a 3 % capacity change moves the SOC less
    // than the solver's step-to-step scatter moves the current; at 1e-5 the signal is clear.
    n.settings.rtol = std::min(n.settings.rtol, kDiagnoseRtol);
    out.started = start_from_recording(rec, n, l);
    if (edit) edit(n, l);
    compared_as = shaft_from_recording(n, l, rec);
    drive.bind_context(n, l);
  });
  const auto observable = model->observable_variables();
  check_against_model(rec, model->system, observable);
  out.driven.assign(drive.driven().begin(), drive.driven().end());
  for (const auto& [column, variable] : compared_as) out.recorded_shafts.push_back(variable.substr(0, variable.find('.')));

  // A log column that drives an input is no measurement of the model, under any other name the
  // map gives it too (the i3 log's speed is the driver's target and would be body.v): its residual
  // is the model driver's tracking error alone.
  const auto drives_it = [&](const std::string& name) {
    if (drive.drives(name)) return true;
    const auto from = rec.mapped_from.find(name);
    if (from == rec.mapped_from.end()) return false;
    for (const std::string& driven : drive.driven())
      if (auto d = rec.mapped_from.find(driven); d != rec.mapped_from.end() && d->second.log_column == from->second.log_column)
        return true;
    return false;
  };
  std::vector<VarId> outputs;
  for (const RecordingColumn& c : rec.columns) {
    if (drives_it(c.name)) continue;
    out.measured.push_back(c.name);
    const auto as = compared_as.find(c.name);
    outputs.push_back(model->system.find(as == compared_as.end() ? c.name : as->second));
  }
  out.roles = model_roles(*model);
  std::vector<std::string> context_found;
  for (const std::string& name : context_signals(*model, out.roles)) {
    const VarId v = model->system.find(name);
    if (v == kNoVar || std::find(observable.begin(), observable.end(), v) == observable.end()) continue;
    context_found.push_back(name);
    outputs.push_back(v);
  }
  const Results results =
      simulate(*model->dae, model->system, model->layout, options_from(model->netlist.settings), outputs);
  for (std::size_t s = 0; s < out.measured.size(); ++s) {
    out.simulated.push_back(at_times(results, s, rec.time));
    // compared as the recording was read: low-passed alike (lowpass.hpp)
    const double tau = rec.find(out.measured[s])->lowpass_s;
    if (tau > 0.0) out.simulated.back() = zero_phase_lowpass(rec.time, out.simulated.back(), tau);
  }
  for (std::size_t c = 0; c < context_found.size(); ++c)
    out.context[context_found[c]] = at_times(results, out.measured.size() + c, rec.time);
  out.model = std::move(model);
  return out;
}

}  // namespace lever::diagnose
