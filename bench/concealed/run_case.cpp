#include <algorithm>
#include <chrono>
#include <filesystem>
#include <ctime>
#include <cmath>
#include <exception>
#include <fstream>
#include <sstream>

#include "bench/concealed/harness.hpp"
#include "bench/concealed/truth_netlist.hpp"
#include "core/atomic_file.hpp"
#include "diagnose/diagnosis.hpp"

namespace lever::concealed {
namespace {

void write_result(const std::string& path, const CaseResult& r) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.precision(17);
    const auto optional = [&](const std::optional<double>& x) -> std::ostream& {
      if (x) out << *x;
      return out;
    };
    out << "error\t" << r.error << "\neffect\t" << r.effect << "\ncomponent\t" << r.component << "\nchannel\t"
        << r.channel << "\n";
    for (const auto& [name, value] : r.parameters) out << "parameter\t" << name << "\t" << value << "\n";
    for (const std::string& alike : r.indistinguishable) out << "indistinguishable\t" << alike << "\n";
    for (const std::string& more : r.later) out << "later\t" << more << "\n";
    for (const auto& [file, e] : r.holdout_energy)
      out << "holdout_energy\t" << file << "\t" << e.first << "\t" << e.second << "\n";
    out << "explanation\t" << r.explanation << "\n";
    out << "energy_before\t";
    optional(r.energy_before) << "\nenergy_after\t";
    optional(r.energy_after) << "\nseconds\t" << r.seconds << "\ncpu_seconds\t" << r.cpu_seconds << "\n";
  });
}

// The battery-energy error [%] of the measured v*i against the simulated, over the samples where
// both are present (as diagnose reports it: measured - simulated, of the simulated). NaN when the
// trace lacks them.
double energy_error_pct(const diagnose::RecordingTraces& t, const std::vector<std::vector<double>>& simulated) {
  const auto at = [&](const std::string& name) -> std::ptrdiff_t {
    const auto it = std::find(t.signals.begin(), t.signals.end(), name);
    return it == t.signals.end() ? -1 : it - t.signals.begin();
  };
  const std::ptrdiff_t v = at("battery.v"), i = at("battery.i");
  if (v < 0 || i < 0 || simulated.size() != t.signals.size()) return std::nan("");
  double measured = 0, model = 0;
  for (std::size_t k = 1; k < t.time.size(); ++k) {
    const double dt = t.time[k] - t.time[k - 1];
    const double pm0 = t.measured[v][k - 1] * t.measured[i][k - 1], pm1 = t.measured[v][k] * t.measured[i][k];
    if (std::isnan(pm0) || std::isnan(pm1)) continue;
    measured += 0.5 * (pm0 + pm1) * dt;
    model += 0.5 * (simulated[v][k - 1] * simulated[i][k - 1] + simulated[v][k] * simulated[i][k]) * dt;
  }
  return model != 0 ? 100 * (measured - model) / std::abs(model) : std::nan("");  // diagnose's sign and base
}

std::string one_line(std::string text) {
  for (char& ch : text)
    if (ch == '\n' || ch == '\t') ch = ' ';
  return text;
}

}  // namespace

CaseResult run_case(const std::string& dir) {
  const CaseFiles c = read_case(dir);
  diagnose::DiagnoseRequest request;
  request.model = base_model_path();
  request.recordings = c.fit_paths();
  request.holdouts = c.holdout_paths();
  request.seed = c.seed;
  CaseResult r;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  try {
    const diagnose::Diagnosis d = diagnose::run_diagnosis(request);
    r.effect = d.verdict.effect;
    r.component = d.verdict.component;
    r.channel = d.verdict.channel;
    for (const auto& p : d.verdict.parameters) r.parameters[p.name] = p.value;
    r.indistinguishable = d.verdict.indistinguishable;
    for (std::size_t k = 1; k < d.found.size(); ++k) r.later.push_back(d.found[k].verdict.effect + "@" + d.found[k].verdict.component);
    r.energy_before = d.holdout_before.energy_error_pct;
    r.energy_after = d.holdout_after.energy_error_pct;
    r.explanation = one_line(d.verdict.explanation);
    for (const diagnose::RecordingTraces& t : d.traces) {
      if (!t.held_out) continue;
      const double before = energy_error_pct(t, t.before);
      // No revised model (none, unexplained, a sensor offset): after is the model as written.
      const double after = energy_error_pct(t, t.after.empty() ? t.before : t.after);
      r.holdout_energy[std::filesystem::path(t.file).filename().string()] = {before, after};
    }
  } catch (const std::exception& e) {
    r.error = one_line(e.what());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  write_result(c.dir + "/result.tsv", r);
  return r;
}

CaseResult read_result(const std::string& dir) {
  CaseResult r;
  std::ifstream in(dir + "/result.tsv");
  if (!in) {
    r.error = "no result.tsv";
    return r;
  }
  for (std::string line; std::getline(in, line);) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const std::string key = line.substr(0, tab), value = line.substr(tab + 1);
    const auto number = [&]() -> std::optional<double> {
      if (value.empty()) return std::nullopt;
      return std::stod(value);
    };
    if (key == "error") r.error = value;
    else if (key == "effect") r.effect = value;
    else if (key == "component") r.component = value;
    else if (key == "channel") r.channel = value;
    else if (key == "energy_before") r.energy_before = number();
    else if (key == "energy_after") r.energy_after = number();
    else if (key == "seconds") r.seconds = std::stod(value);
    else if (key == "cpu_seconds") r.cpu_seconds = std::stod(value);
    else if (key == "explanation") r.explanation = value;
    else if (key == "holdout_energy") {
      std::vector<std::string> f;
      std::stringstream fields(value);
      for (std::string x; std::getline(fields, x, '\t');) f.push_back(x);
      if (f.size() == 3) r.holdout_energy[f[0]] = {std::stod(f[1]), std::stod(f[2])};
    }
    else if (key == "indistinguishable") r.indistinguishable.push_back(value);
    else if (key == "later") r.later.push_back(value);
    else if (key == "parameter") {
      const auto second = value.find('\t');
      if (second != std::string::npos) r.parameters[value.substr(0, second)] = std::stod(value.substr(second + 1));
    }
  }
  return r;
}

}  // namespace lever::concealed
