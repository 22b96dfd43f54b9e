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
#include "core/error.hpp"

namespace lever::concealed {
namespace {

namespace fs = std::filesystem;

// Draws until the truth can be recorded: a thermostatic load switches in a fitting recording, and
// the car completes every cycle (a pack drawn cold with a steep resistance law may not carry
// US06's power: no car records that drive, so the draw is redone, as the README says).
constexpr int kAttempts = 20;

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

// What an offset on battery.v or battery.i adds to the measured energy, the integral of v*i: the
// offset times the integral of the other factor.
double offset_energy(const Results& r, const SensorOffset& offset) {
  if (offset.channel.empty()) return 0;
  const std::string other = offset.channel == "battery.i" ? "battery.v" : "battery.i";
  return offset.offset * integral(r.time, column(r, other));
}

}  // namespace

CaseFiles make_case(const CaseSpec& spec, const std::string& dir) {
  if (!(spec.sample_hz > 0)) throw std::runtime_error("sample_hz must be positive");
  if (spec.fit_cycles.empty()) throw std::runtime_error("a case needs a fitting cycle");
  if (spec.size && !(*spec.size > 0)) throw std::runtime_error("size must be positive (a magnitude in the kind's unit)");
  const auto& names = kind_names();
  if (spec.effect != "null" && std::find(names.begin(), names.end(), spec.effect) == names.end())
    throw std::runtime_error("unknown effect '" + spec.effect + "' (expected null or one of the kinds)");
  std::vector<std::string> signals = recording_signals(spec.channels);  // checks the set
  fs::create_directories(dir);
  CaseFiles c;
  c.dir = fs::absolute(dir).lexically_normal().string();
  c.truth_netlist = c.dir + "/truth.toml";
  c.truth_json = c.dir + "/truth.json";
  c.manifest = c.dir + "/case.tsv";
  c.seed = spec.seed;
  c.channels = spec.channels;

  std::vector<std::string> cycles = spec.fit_cycles;
  cycles.insert(cycles.end(), spec.holdout_cycles.begin(), spec.holdout_cycles.end());
  const std::vector<std::string> label = labels(cycles);
  const bool thermostatic = spec.effect == "thermostatic_load";
  for (const char* always : {"battery.P", "battery.v", "battery.i"})
    if (std::find(signals.begin(), signals.end(), always) == signals.end()) signals.push_back(always);
  if (thermostatic) signals.push_back("truth_thermo.on");

  Effect effect;
  std::string last_reason;
  std::vector<Conditions> conditions;
  std::vector<Results> runs;
  for (int attempt = 0;; ++attempt) {
    if (attempt == kAttempts)
      throw std::runtime_error("no recordable truth in " + std::to_string(kAttempts) + " draws (" + last_reason + ")");
    std::mt19937 rng = stream(spec.seed, 0, attempt);
    effect = draw_effect(spec.effect, rng, spec.size);
    write_text(c.truth_netlist, variant_text(base_model_path(), interval_text(1 / spec.sample_hz) + effect.netlist,
                                             truth_components_path()));
    std::vector<std::string> with_power = signals;
    for (const std::string& s : {effect.power_signal, effect.energy_signal})
      if (!s.empty()) with_power.push_back(s);
    conditions.clear();
    runs.clear();
    bool switched = false, completed = true;
    for (std::size_t k = 0; k < cycles.size() && completed; ++k) {
      conditions.push_back(draw_conditions(effect.truth, k, rng));
      const std::string netlist = c.dir + "/truth_" + label[k] + ".toml";
      write_text(netlist, variant_text("truth.toml", conditions_text(conditions.back())));
      try {
        runs.push_back(simulate_on_cycle(netlist, cycle_file(cycles[k]), with_power));
      } catch (const SolverError& e) {
        completed = false;
        last_reason = e.what();
        last_reason = last_reason.substr(0, last_reason.find('\n'));
        continue;
      }
      if (thermostatic && k < spec.fit_cycles.size()) switched = switched || switches(runs.back());
    }
    if (completed && thermostatic && !switched) last_reason = "the thermostatic load did not switch";
    if (completed && (!thermostatic || switched)) {
      c.draws = attempt + 1;
      break;
    }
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
    r.energy_measured = write_recording(runs[k], r.path, spec.channels, offset, rng);
    // The model as written, from the same initial state: the size of the effect.
    const std::string base = c.dir + "/base_" + label[k] + ".toml";
    write_text(base, variant_text(base_model_path(), interval_text(1 / spec.sample_hz) + conditions_text(conditions[k])));
    const Results b = simulate_on_cycle(base, cycle_file(cycles[k]), {"battery.P"});
    r.energy_base = integral(b.time, column(b, "battery.P"));
    const double offset_error = offset_energy(runs[k], offset);
    r.energy_moved = r.energy_truth - r.energy_base + offset_error;
    if (!effect.energy_signal.empty()) {
      const auto e = column(runs[k], effect.energy_signal);
      r.energy_effect = e.back() - e.front();
    } else if (!effect.power_signal.empty()) r.energy_effect = integral(runs[k].time, column(runs[k], effect.power_signal));
    else if (!offset.channel.empty()) r.energy_effect = offset_error;
    else r.energy_effect = r.energy_truth - r.energy_base;
    c.recordings.push_back(r);
  }
  write_truth_json(c);
  write_manifest(c);
  return c;
}

}  // namespace lever::concealed
