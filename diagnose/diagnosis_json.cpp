#include "diagnose/diagnosis_json.hpp"

#include "core/json_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace lever::diagnose {
namespace {

// A recording's key: its path as given, so that a/trip.csv and b/trip.csv stay two.
std::string file_name(const std::string& path) { return path; }

template <class T, class F>
std::string json_list(const std::vector<T>& items, F&& item, const std::string& separator = ", ") {
  std::string out = "[";
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? separator : "") + item(items[k]);
  return out + "]";
}

// "signals", "time_windows" and "regions" of one recording or of all of them.
std::string located(const std::vector<std::string>& signals, const std::vector<TimeWindow>& windows,
                    const std::vector<RegionBin>& regions, const std::string& indent) {
  const auto window = [](const TimeWindow& w) { return "[" + json_number(w.first) + ", " + json_number(w.second) + "]"; };
  const auto region = [](const RegionBin& b) {
    return "{\"bin\": " + json_string(b.bin) + ", \"signal\": " + json_string(b.signal) +
           ", \"mean_residual\": " + json_number(b.mean_residual) +
           ", \"mean_residual_pct_of_range\": " + json_number(100.0 * b.mean_normalised) +
           ", \"samples\": " + std::to_string(b.samples) + "}";
  };
  return indent + "\"signals\": " + json_list(signals, json_string) + ",\n" + indent +
         "\"time_windows\": " + json_list(windows, window) + ",\n" + indent +
         "\"regions\": " + json_list(regions, region, ",\n" + indent + "  ");
}

// Each bin's mean weighted by its samples over all recordings.
std::vector<RegionBin> pooled(const std::vector<Mismatch>& mismatches) {
  std::vector<RegionBin> out;
  for (const Mismatch& m : mismatches)
    for (const RegionBin& b : m.regions) {
      auto it = std::find_if(out.begin(), out.end(), [&](const RegionBin& o) { return o.bin == b.bin && o.signal == b.signal; });
      if (it == out.end()) it = out.insert(out.end(), {b.bin, b.signal, 0.0, 0.0, 0});
      it->mean_residual += b.mean_residual * double(b.samples);
      it->mean_normalised += b.mean_normalised * double(b.samples);
      it->samples += b.samples;
    }
  for (RegionBin& b : out) b.mean_residual /= double(b.samples), b.mean_normalised /= double(b.samples);
  return out;
}

// The component named by most recordings, the first of them on a tie; "" when none is named.
std::string component_of(const std::vector<Mismatch>& mismatches) {
  std::string best;
  long most = 0;
  for (const Mismatch& m : mismatches) {
    const long n = std::count_if(mismatches.begin(), mismatches.end(), [&](const Mismatch& o) { return o.component == m.component; });
    if (!m.component.empty() && n > most) best = m.component, most = n;
  }
  return best;
}

std::string mismatch_json(const std::vector<Mismatch>& mismatches) {
  std::vector<std::string> signals, evidence;
  std::vector<TimeWindow> windows;  // each recording's union over signals, recordings in order
  for (const Mismatch& m : mismatches) {
    for (const std::string& s : m.flagged)
      if (std::find(signals.begin(), signals.end(), s) == signals.end()) signals.push_back(s);
    windows.insert(windows.end(), m.time_windows.begin(), m.time_windows.end());
    for (const std::string& e : m.evidence) evidence.push_back(file_name(m.recording) + ": " + e);
  }
  std::string text;
  for (const std::string& e : evidence) text += (text.empty() ? "" : "\n") + e;
  std::string out = ",\n  \"mismatch\": {\n" + located(signals, windows, pooled(mismatches), "    ") +
                    ",\n    \"component\": " + json_string(component_of(mismatches)) + ",\n    \"evidence\": " + json_string(text) + ",\n    \"recordings\": {";
  for (std::size_t r = 0; r < mismatches.size(); ++r) {
    const Mismatch& m = mismatches[r];
    out += (r ? ",\n      " : "\n      ") + json_string(file_name(m.recording)) + ": {\n" +
           located(m.flagged, m.time_windows, m.regions, "        ") +
           ",\n        \"component\": " + json_string(m.component) + "\n      }";
  }
  return out + (mismatches.empty() ? "}\n  }" : "\n    }\n  }");
}

std::string parameters_json(const std::vector<FittedParameter>& parameters) {
  std::string out = "{";
  for (std::size_t k = 0; k < parameters.size(); ++k) out += (k ? ", " : "") + json_string(parameters[k].name) + ": " + json_number(parameters[k].value);
  out += "}, \"uncertainty\": {";
  for (std::size_t k = 0; k < parameters.size(); ++k) out += (k ? ", " : "") + json_string(parameters[k].name) + ": " + json_number(parameters[k].sigma);
  out += "}, \"units\": {";
  for (std::size_t k = 0; k < parameters.size(); ++k) out += (k ? ", " : "") + json_string(parameters[k].name) + ": " + json_string(parameters[k].unit);
  out += "}, \"fixed\": [";
  bool first = true;
  for (const FittedParameter& p : parameters)
    if (!p.fitted) out += (first ? "" : ", ") + json_string(p.name), first = false;
  return out + "]";
}

std::string candidate_json(const CandidateResult& c) {
  return "{\"effect\": " + json_string(c.effect) + ", \"component\": " + json_string(c.component) +
         (c.channel.empty() ? std::string() : ", \"channel\": " + json_string(c.channel)) +
         ", \"parameters\": " + parameters_json(c.parameters) + ", \"delta_bic\": " + json_number(c.delta_bic) + ", \"delta_bic_calibrated\": " + json_number(c.delta_bic_calibrated) + ", \"prior_penalty\": " + json_number(c.prior_penalty) +
         ", \"holdout_gain_pct\": " + json_number(c.holdout_gain_pct) + ", \"energy_share_pct\": " +
         json_number(c.energy_share_pct) + ", \"passed\": " + (c.passed ? "true" : "false") +
         ", \"reason\": " + json_string(c.reason) + "}";
}

std::string figures_json(const HoldoutFigures& f) {
  std::string out = "{\"nrmse\": {";
  std::size_t k = 0;
  for (const auto& [name, value] : f.nrmse) out += (k++ ? ", " : "") + json_string(name) + ": " + json_number(value);
  return out + "}, \"energy_error_pct\": " + (f.energy_error_pct ? json_number(*f.energy_error_pct) : std::string("null")) + "}";
}

std::string verdict_json(const Verdict& v) {
  return "{\"effect\": " + json_string(v.effect) + ", \"component\": " + json_string(v.component) +
         (v.channel.empty() ? std::string() : ", \"channel\": " + json_string(v.channel)) +
         ", \"parameters\": " + parameters_json(v.parameters) + ", \"indistinguishable\": " +
         json_list(v.indistinguishable, json_string) + ", \"separations\": " + json_list(v.separations, json_string) +
         ", \"explanation\": " + json_string(v.explanation) +
         (v.why.empty() ? std::string() : ", \"why\": " + json_string(v.why)) + "}";
}

std::string energy_json(const std::map<std::string, double>& energy) {
  std::string out = "{";
  std::size_t k = 0;
  for (const auto& [file, joules] : energy) out += (k++ ? ", " : "") + json_string(file) + ": " + json_number(joules);
  return out + "}";
}

// An entry of `verdicts`: the verdict, its evidence in its round and its own held-out figures.
std::string found_json(const FoundEffect& f) {
  std::string v = verdict_json(f.verdict);
  v.pop_back();
  return v + ", \"evidence\": " + candidate_json(f.evidence) + ",\n     \"holdout\": {\"before\": " +
         figures_json(f.holdout_before) + ", \"after\": " + figures_json(f.holdout_after) +
         "},\n     \"energy_J\": " + energy_json(f.energy_J) + "}";
}

std::string defect_json(const RecordingDefect& x) {
  return "{\"channel\": " + (x.channel.empty() ? std::string("null") : json_string(x.channel)) + ", \"kind\": " +
         json_string(x.kind) + ", \"t_start\": " + json_number(x.t_start) + ", \"t_end\": " + json_number(x.t_end) +
         ", \"samples\": " + std::to_string(x.samples) + ", \"detail\": " + json_string(x.detail) + "}";
}

std::string optional_json(const std::optional<double>& v) { return v ? json_number(*v) : std::string("null"); }

// How a recording was driven and started, and its energies (replay.hpp).
std::string replay_json(const Replay& r) {
  std::string inferred = "{";
  for (std::size_t k = 0; k < r.inferred.size(); ++k)
    inferred += (k ? ", " : "") + json_string(r.inferred[k].instance + "." + r.inferred[k].parameter) + ": " +
                json_number(r.inferred[k].value);
  return "{\"driven\": " + json_list(r.driven, json_string) + ", \"context\": " + json_list(r.context, json_string) +
         ", \"recorded_shafts\": " + json_list(r.recorded_shafts, json_string) + ", \"started\": " +
         json_list(r.started, json_string) + ", \"inferred_starts\": " + inferred + "}, \"recorded_energy_J\": " +
         optional_json(r.recorded_energy_J) + ", \"simulated_energy_J\": " + optional_json(r.simulated_energy_J) +
         ", \"energy_error_pct\": " + optional_json(r.energy_error_pct) + "}";
}

std::string recordings_json(const std::vector<RecordingFigures>& recordings) {
  std::string out = "{";
  for (std::size_t k = 0; k < recordings.size(); ++k) {
    const RecordingFigures& r = recordings[k];
    out += (k ? ",\n    " : "\n    ") + json_string(r.before.recording) + ": {\"full_path\": " + json_string(r.before.full_path) +
           ", \"role\": " + json_string(r.held_out ? "held out" : "fitted (in-sample)") +
           ", \"allowed_energy_error_pct\": " + json_number(r.allowed_energy_pct) +
           ", \"effect_energy_J\": " + optional_json(r.effect_energy_J) + ",\n      \"before\": " + replay_json(r.before) +
           ",\n      \"after\": " + (r.after ? replay_json(*r.after) : std::string("null")) + "}";
  }
  return out + (recordings.empty() ? "}" : "\n  }");
}

}  // namespace

std::string diagnosis_json(const Diagnosis& d, const std::string& revised_model_path) {
  std::string out = diagnosis_json(d.baselines, d.mismatches);
  out.erase(out.find_last_of('}'));  // reopen the object
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  out += ",\n  \"defects\": {";
  for (std::size_t k = 0; k < d.defects.size(); ++k)
    out += (k ? ", " : "") + json_string(file_name(d.defects[k].first)) + ": " + json_list(d.defects[k].second, defect_json);
  out += "}";
  out += ",\n  \"recordings\": " + recordings_json(d.recordings);
  out += ",\n  \"candidates\": " + json_list(d.candidates, candidate_json, ",\n    ");
  out += ",\n  \"verdict\": " + verdict_json(d.verdict);
  out += ",\n  \"verdicts\": " + json_list(d.found, found_json, ",\n    ");
  out += ",\n  \"energy_J\": " + (d.found.empty() ? std::string("{}") : energy_json(d.found.front().energy_J));
  std::string remaining = verdict_json(d.remaining);
  remaining.pop_back();
  out += ",\n  \"remaining\": " + remaining + ", \"candidates\": " + json_list(d.remaining_candidates, candidate_json, ",\n    ") + "}";
  out += ",\n  \"holdout\": {\"before\": " + figures_json(d.holdout_before) + ",\n              \"after\": " +
         figures_json(d.holdout_after) + "}";
  out += ",\n  \"revised_model\": " + (revised_model_path.empty() ? std::string("null") : json_string(revised_model_path));
  out += ",\n  \"seconds\": " + json_number(d.seconds) + ",\n  \"evaluations\": " + std::to_string(d.evaluations) + "\n}\n";
  return out;
}

std::string diagnosis_json(const std::vector<Baseline>& baselines, const std::vector<Mismatch>& mismatches) {
  std::string out = "{\n  \"baseline\": {";
  for (std::size_t r = 0; r < baselines.size(); ++r) {
    const Baseline& b = baselines[r];
    out += (r ? ",\n    " : "\n    ") + json_string(file_name(b.recording)) +
           ": {\n      \"signals\": {";
    for (std::size_t s = 0; s < b.signals.size(); ++s) {
      const SignalBaseline& sig = b.signals[s];
      out += (s ? ",\n        " : "\n        ") + json_string(sig.name) + ": {\"rmse\": " + json_number(sig.figures.rmse) +
             ", \"nrmse\": " + json_number(sig.figures.nrmse) + "}";
    }
    out += b.signals.empty() ? "},\n" : "\n      },\n";
    out += "      \"battery_energy_error_pct\": " +
           (b.battery_energy_error_pct ? json_number(*b.battery_energy_error_pct) : std::string("null")) + "\n    }";
  }
  out += baselines.empty() ? "}" : "\n  }";
  if (!mismatches.empty()) out += mismatch_json(mismatches);
  out += "\n}\n";
  return out;
}

}  // namespace lever::diagnose
