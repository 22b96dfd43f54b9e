// make_case: draws the effect and the recordings' initial states, simulates the truth and writes
// the recordings with their measurement errors.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "bench/concealed/case_files.hpp"
#include "bench/concealed/concealed.hpp"
#include "bench/concealed/effects.hpp"
#include "bench/concealed/recording_writer.hpp"
#include "bench/concealed/simulate_truth.hpp"
#include "bench/concealed/truth_netlist.hpp"

namespace lever::concealed {
namespace {

namespace fs = std::filesystem;

constexpr int kAttempts = 20;  // thermostatic_load: draws until the load switches

// Independent streams per purpose, so a redraw of one leaves the others as they were.
std::mt19937 stream(unsigned seed, unsigned purpose, unsigned index) {
  std::seed_seq seq{seed, purpose, index};
  return std::mt19937(seq);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

// File labels from the cycles: udds, or a file's stem; a repeated one gets its position appended.
std::vector<std::string> labels(const std::vector<std::string>& cycles) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    std::string label = fs::path(cycle_file(cycles[k])).stem().string();
    if (std::find(out.begin(), out.end(), label) != out.end()) label += "_" + std::to_string(k);
    out.push_back(label);
  }
  return out;
}

// The thermostatic load switches (off to on or back) at least once: its thresholds show.
bool switches(const Results& r) {
  const auto on = column(r, "truth_thermo.on");
  return std::adjacent_find(on.begin(), on.end(), [](double a, double b) { return (a > 0.5) != (b > 0.5); }) != on.end();
}

}  // namespace

CaseFiles make_case(const CaseSpec& spec, const std::string& dir) {
  if (!(spec.sample_hz > 0)) throw std::runtime_error("sample_hz must be positive");
  if (spec.fit_cycles.empty()) throw std::runtime_error("a case needs a fitting cycle");
  const auto& names = effect_names();
  if (spec.effect != "null" && std::find(names.begin(), names.end(), spec.effect) == names.end())
    throw std::runtime_error("unknown effect '" + spec.effect + "' (expected null or one of the library's)");
  fs::create_directories(dir);
  CaseFiles c;
  c.dir = fs::absolute(dir).lexically_normal().string();
  c.truth_netlist = c.dir + "/truth.toml";
  c.truth_json = c.dir + "/truth.json";
  c.manifest = c.dir + "/case.tsv";
  c.seed = spec.seed;

  std::vector<std::string> cycles = spec.fit_cycles;
  cycles.insert(cycles.end(), spec.holdout_cycles.begin(), spec.holdout_cycles.end());
  const std::vector<std::string> label = labels(cycles);
  const bool thermostatic = spec.effect == "thermostatic_load";
  std::vector<std::string> signals = recording_signals();
  signals.push_back("battery.P");
  if (thermostatic) signals.push_back("truth_thermo.on");

  Effect effect;
  std::vector<Conditions> conditions;
  std::vector<Results> runs;
  for (int attempt = 0;; ++attempt) {
    if (attempt == kAttempts)
      throw std::runtime_error("the thermostatic load did not switch in " + std::to_string(kAttempts) + " draws");
    std::mt19937 rng = stream(spec.seed, 0, attempt);
    effect = draw_effect(spec.effect, rng);
    write_text(c.truth_netlist, variant_text(base_model_path(), interval_text(1 / spec.sample_hz) + effect.netlist));
    conditions.clear();
    runs.clear();
    bool switched = false;
    for (std::size_t k = 0; k < cycles.size(); ++k) {
      conditions.push_back(draw_conditions(effect.truth, k, rng));
      const std::string netlist = c.dir + "/truth_" + label[k] + ".toml";
      write_text(netlist, variant_text("truth.toml", conditions_text(conditions.back())));
      runs.push_back(simulate_on_cycle(netlist, cycle_file(cycles[k]), signals));
      if (thermostatic && k < spec.fit_cycles.size()) switched = switched || switches(runs.back());
    }
    if (!thermostatic || switched) break;
  }
  c.truth = effect.truth;

  const SensorOffset offset{effect.truth.channel, effect.offset};
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    RecordingInfo r;
    r.cycle = cycles[k];
    r.path = c.dir + "/" + label[k] + ".csv";
    r.netlist = c.dir + "/truth_" + label[k] + ".toml";
    r.held_out = k >= spec.fit_cycles.size();
    r.soc_start = conditions[k].soc;
    r.t_start = conditions[k].temperature;
    r.energy_truth = integral(runs[k].time, column(runs[k], "battery.P"));
    std::mt19937 rng = stream(spec.seed, 1, static_cast<unsigned>(k));
    r.energy_measured = write_recording(runs[k], r.path, offset, rng);
    // The model as written, from the same initial state: the size of the effect.
    const std::string base = c.dir + "/base_" + label[k] + ".toml";
    write_text(base, variant_text(base_model_path(), interval_text(1 / spec.sample_hz) + conditions_text(conditions[k])));
    const Results b = simulate_on_cycle(base, cycle_file(cycles[k]), {"battery.P"});
    r.energy_base = integral(b.time, column(b, "battery.P"));
    c.recordings.push_back(r);
  }
  write_truth_json(c);
  write_manifest(c);
  return c;
}

}  // namespace lever::concealed
