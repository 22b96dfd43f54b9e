// Recordings of the Volt EV (models/volt_ev.toml) with one concealed physical effect, for proving
// `lever diagnose` (docs/diagnose.md): the truth netlist, its recordings with measurement errors,
// and what was concealed.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lever::concealed {

// The kinds of concealed effect the generator draws: those a template of diagnose's library
// (docs/diagnose.md) describes, then those outside it (made of bench/concealed/truth_components.toml).
const std::vector<std::string>& library_kinds();
const std::vector<std::string>& outside_kinds();
const std::vector<std::string>& kind_names();  // library_kinds() then outside_kinds()
// Every effect name diagnose's template library has (docs/diagnose.md, "The candidate library"),
// written out here rather than read from diagnose: an out-of-library truth must never get one.
const std::vector<std::string>& template_names();

// The recorded channel sets, each adding to the one before: speed, pack voltage and current; the
// SOC; the pack temperature; the motor speeds and torques.
const std::vector<std::string>& channel_set_names();

struct CaseSpec {
  std::string effect;  // a kind (kind_names()) or "null"
  unsigned seed = 1;
  std::vector<std::string> fit_cycles, holdout_cycles;  // udds, hwfet, us06 or a cycle CSV path
  double sample_hz = 10;
  std::string channels = "vi_soc_temp";  // one of channel_set_names()
  std::optional<double> size;            // the effect's size in its kind's unit; default: drawn
};

struct Truth {
  std::string kind;       // the kind drawn ("null" for a null case)
  std::string effect;     // the template name a diagnosis should give, "none" for a null case; for an
                          // out-of-library kind its own name, which no template has
  std::string component;  // existing instance it is attributed to
  std::string channel;    // sensor_offset only: the offset column
  std::map<std::string, double> parameters;  // SI; a null case lists its perturbed parameters as inst.param
  bool in_library = true;  // false: no template describes it (a discovered form or `unexplained` is right)
  std::string form;        // plain words: the law concealed
  double size = 0;         // the drawn size, in size_name's unit (0 for a null case)
  std::string size_name;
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
  // What the effect itself draws or dissipates [J]: the integral of its own power (a load's P_elec,
  // a drag's P_loss), an offset's error in v*i, or for a parameter change energy_truth - energy_base.
  double energy_effect = 0;
  // How far the effect moves the recording's battery energy as measured (noise aside) from the
  // model as written: energy_truth - energy_base, plus a sensor offset's error [J].
  double energy_moved = 0;
  double moved_share() const { return energy_base != 0 ? energy_moved / energy_base : 0; }
};

struct CaseFiles {
  std::string dir;
  std::string truth_netlist;  // truth.toml
  std::string truth_json;     // truth.json
  std::string manifest;       // case.tsv: what `lever_concealed run-case` reads back
  unsigned seed = 1;
  std::string channels;       // the recorded channel set
  int draws = 1;              // draws of the effect and start states until the truth was recordable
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
