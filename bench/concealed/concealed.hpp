// Recordings of the Volt EV (models/volt_ev.toml) with one concealed physical effect, for proving
// `lever diagnose` (docs/diagnose.md): the truth netlist, its recordings with measurement errors,
// and what was concealed.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace lever::concealed {

// The effect names of the candidate library (docs/diagnose.md), in the order the proof cycles them.
const std::vector<std::string>& effect_names();

struct CaseSpec {
  std::string effect;  // a library name or "null"
  unsigned seed = 1;
  std::vector<std::string> fit_cycles, holdout_cycles;  // udds, hwfet, us06 or a cycle CSV path
  double sample_hz = 10;
};

struct Truth {
  std::string effect;     // library name, or "none" for a null case
  std::string component;  // existing instance it is attributed to
  std::string channel;    // sensor_offset only: the offset column
  std::map<std::string, double> parameters;  // SI; a null case lists its perturbed parameters as inst.param
};

struct RecordingInfo {
  std::string cycle;       // as given
  std::string path;        // the recording CSV
  std::string netlist;     // the truth variant that produced it
  bool held_out = false;
  double soc_start = 0, t_start = 0;  // initial SOC and pack temperature [K] (= T_amb)
  double energy_truth = 0;     // battery energy of the truth simulation [J]
  double energy_base = 0;      // of models/volt_ev.toml with the same initial state [J]
  double energy_measured = 0;  // from the written battery.v, battery.i [J]
};

struct CaseFiles {
  std::string dir;
  std::string truth_netlist;  // truth.toml
  std::string truth_json;     // truth.json
  std::string manifest;       // case.tsv: what `lever_concealed run-case` reads back
  unsigned seed = 1;
  Truth truth;
  std::vector<RecordingInfo> recordings;  // fitting, then held out

  std::vector<std::string> fit_paths() const;
  std::vector<std::string> holdout_paths() const;
};

// Writes the case into dir (created if needed). Deterministic for a given spec. Throws
// std::runtime_error for an unknown effect, lever's InputError/SolverError for a bad cycle or run.
CaseFiles make_case(const CaseSpec& spec, const std::string& dir);

// The manifest written by make_case, read back (paths absolute).
CaseFiles read_case(const std::string& dir);

}  // namespace lever::concealed
