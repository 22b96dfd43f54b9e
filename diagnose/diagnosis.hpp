// The whole of `lever diagnose` (issue 5, docs/diagnose.md): baseline and mismatch on the fitting
// recordings, the candidate effects inserted and fitted, the gates, the verdict, and the before/after
// figures on the held-out recordings.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnose/baseline.hpp"
#include "diagnose/effect_edit.hpp"
#include "diagnose/mismatch_region.hpp"
#include "diagnose/recording_defects.hpp"
#include "diagnose/replay.hpp"

namespace lever::diagnose {

struct DiagnoseRequest {
  std::string model;                       // netlist path
  std::vector<std::string> recordings;     // fitted on
  std::vector<std::string> holdouts;       // never fitted on: every before/after figure
  unsigned seed = 1;                       // multi-start order of the fits (results are deterministic per seed)
  // Called as the fits progress: done and total evaluations (simulations of all fitting recordings).
  std::function<void(int done, int total, const std::string& what)> progress;
  // Column map applied to every recording and holdout (foreign logs, log_map.hpp); "": lever's format.
  std::string map;
};

struct FittedParameter {
  std::string name;      // as the component names it ("P", "c0", "r_Ea_extra", "offset", ...)
  std::string unit;      // SI unit text, "" when dimensionless
  double value = 0.0;
  double sigma = 0.0;    // 1-sigma uncertainty (Gauss-Newton covariance inflated for autocorrelation); NaN: unresolved
  bool fitted = true;    // false: the data did not ask for it, it stays at the model's value (no effect)
};

struct CandidateResult {
  std::string effect;     // library name: drag_torque, constant_load, ...
  std::string component;  // instance path it attaches to or changes (mgb, battery, body, ...)
  std::string channel;    // sensor_offset only: the measured channel
  std::vector<FittedParameter> parameters;
  double delta_bic = 0.0;          // BIC(with effect) - BIC(model as written); < 0 favours the effect; ranks them
  double delta_bic_calibrated = 0.0;  // the same, both sides with the model's own parameters calibrated
                                      // within their tolerance: the evidence gate
  double prior_penalty = 0.0;      // -2 ln of the physical prior at the fitted values; with delta_bic it ranks
  double holdout_gain_pct = 0.0;   // reduction of the held-out weighted squared residual, %: in the
                                   // first round (and at a shaft as recorded) over the channels it moves
  double holdout_rank_gain_pct = 0.0;  // the same over one channel set for every candidate (all of them;
                                       // at a shaft as recorded its own): what decides among effects alike
  double energy_share_pct = 0.0;   // battery-energy change it makes over the fitting recordings, % of it
  bool passed = false;
  std::string reason;              // why it passed or which gate it failed, plain words
};

struct HoldoutFigures {
  std::map<std::string, double> nrmse;       // per measured signal, pooled over the held-out recordings
  std::optional<double> energy_error_pct;    // pooled battery-energy error
};

// One recording's measured and simulated channels for the report.
struct RecordingTraces {
  std::string file;
  bool held_out = false;
  std::vector<double> time;
  std::vector<std::string> signals;                 // measured columns
  std::vector<std::vector<double>> measured;        // per signal, SI (NaN: missing)
  std::vector<std::vector<double>> before;          // model as written
  std::vector<std::vector<double>> after;           // revised model (empty when the verdict is none/unexplained)
  std::vector<TimeWindow> windows;                  // flagged mismatch windows (fitting recordings)
  std::vector<double> speed, power;                 // body.v [m/s], battery.P [W] as simulated (operating region)
};

struct Verdict {
  std::string effect;     // a library name, "none" or "unexplained"
  std::string component;
  std::string channel;
  std::vector<FittedParameter> parameters;
  std::vector<std::string> indistinguishable;  // "effect@component" the data fit as well (a set, not a guess)
  std::string explanation;                     // plain words
  std::string why = "";                        // why it won over the runners-up, plain words ("" for none)
  std::vector<std::string> separations = {};   // for the first of `indistinguishable`: why they are a set, what would separate them
};

// One effect found, in the order found: each later one was fitted with the earlier ones in the model.
struct FoundEffect {
  Verdict verdict;
  CandidateResult evidence;                      // its figures in its round (delta BIC, held-out gain, ...)
  HoldoutFigures holdout_before, holdout_after;  // held out, without and with it (earlier effects in both)
  std::map<std::string, double> energy_J;        // per recording file name: what it draws or dissipates [J]
  std::string where;                             // plain words
};

// One recording as diagnose drove it, before and after: fitting ones are in-sample.
struct RecordingFigures {
  bool held_out = false;
  Replay before;                 // the model as written, as the first round simulated it
  std::optional<Replay> after;   // the revised netlist replayed (replay.hpp): what `lever simulate
                                 // model_revised.toml --replay` gives; empty when no effect is named
  std::optional<double> effect_energy_J;  // what the named effects draw or dissipate over it
  // The energy error noise and the declared tolerances allow it, % (noise_energy_pct): beyond
  // it the model does not explain the recording.
  double allowed_energy_pct = 0.0;
};

struct Diagnosis {
  // Recording defects found and excluded (recording_defects.hpp), per recording file, fitting then held out.
  std::vector<std::pair<std::string, std::vector<RecordingDefect>>> defects;
  std::vector<Baseline> baselines;       // fitting recordings
  std::vector<Mismatch> mismatches;      // fitting recordings
  std::vector<CandidateResult> candidates;  // best first
  Verdict verdict;                       // the first effect found (or none, unexplained)
  std::vector<FoundEffect> found;        // every effect found, in order (the first is `verdict`)
  Verdict remaining;                     // what the last round said once the found effects were in
  std::vector<CandidateResult> remaining_candidates;  // and its candidates, best first
  HoldoutFigures holdout_before, holdout_after;  // the model as written; with every found effect
  std::vector<RecordingTraces> traces;   // fitting recordings, then held-out ones
  std::vector<RecordingFigures> recordings;  // fitting recordings, then held-out ones
  // What the found effects add to the netlist (DIR/model_revised.toml renders it with
  // effect_variant_text); empty for none, unexplained and a sensor offset (the model was right).
  EffectEdit revised_edit;
  std::string revised_where;             // plain words: where the effect went
  double seconds = 0.0;                  // wall time of the whole diagnosis
  int evaluations = 0;                   // simulations of every fitting (or held-out) recording
};

// Runs the diagnosis. Bad input: InputError (exit 2); solver failure of the model as written: SolverError.
Diagnosis run_diagnosis(const DiagnoseRequest& request);

// The recordings, the one the found effects move most (their energy over the model's) first: the
// order in which stdout and the report show before and after.
std::vector<const RecordingFigures*> recordings_by_effect_share(const Diagnosis& d);

}  // namespace lever::diagnose
