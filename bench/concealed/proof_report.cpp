// proof.md: the per-case table and the summary figures of the proof.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "bench/concealed/harness.hpp"

namespace lever::concealed {
namespace {

constexpr double kParameterTolerance = 0.15;  // relative
constexpr double kThresholdTolerance = 1.0;   // K, T_on and T_off

std::string fmt(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}
std::string fmt(const std::optional<double>& x) { return x ? fmt("%+.2f", *x) : "-"; }
std::string share(int n, int total) {
  return std::to_string(n) + "/" + std::to_string(total) + (total ? fmt(" (%.0f %%)", 100.0 * n / total) : "");
}

bool is_threshold(const std::string& name) { return name == "T_on" || name == "T_off"; }

// A held-out energy error under this before the effect is inserted leaves nothing to halve: the
// effect moved the voltage or the SOC, not the energy (resistance, capacity, a voltage offset).
constexpr double kEnergyErrorWorthHalving = 1.0;  // [%]

struct Score {
  bool effect = false, component = false, parameters = false, energy = false;
  bool effect_in_set = false;  // the truth is the verdict or among those it reports as fitting alike
  bool energy_matters = false;  // the held-out energy error before was >= kEnergyErrorWorthHalving
  std::string parameter_text;
};

Score score(const Truth& truth, const CaseResult& r) {
  Score s;
  s.effect = r.error.empty() && r.effect == truth.effect;
  s.component = r.error.empty() && r.component == truth.component;
  s.effect_in_set = s.effect;
  for (const std::string& alike : r.indistinguishable)
    s.effect_in_set = s.effect_in_set || alike.substr(0, alike.find('@')) == truth.effect;
  s.parameters = s.effect && !truth.parameters.empty();
  std::string text;
  for (const auto& [name, value] : truth.parameters) {
    if (truth.effect == "drag_torque" && name == "c2") continue;  // the truth has none: reported, not compared
    const auto fitted = r.parameters.find(name);
    if (!s.effect) continue;
    if (fitted == r.parameters.end()) {
      s.parameters = false;
      text += name + " missing; ";
      continue;
    }
    if (is_threshold(name)) {
      const double error = fitted->second - value;
      s.parameters = s.parameters && std::abs(error) <= kThresholdTolerance;
      text += name + " " + fmt("%+.2f K", error) + "; ";
    } else {
      const double error = (fitted->second - value) / std::abs(value);
      s.parameters = s.parameters && std::abs(error) <= kParameterTolerance;
      text += name + " " + fmt("%+.1f %%", 100 * error) + "; ";
    }
  }
  if (s.effect && truth.effect == "drag_torque") {
    const auto c2 = r.parameters.find("c2");
    if (c2 != r.parameters.end()) text += "c2 fit " + fmt("%.3g", c2->second) + "; ";
  }
  if (text.size() >= 2) text.resize(text.size() - 2);
  s.parameter_text = text.empty() ? "-" : text;
  s.energy = r.energy_before && r.energy_after && std::abs(*r.energy_after) <= 0.5 * std::abs(*r.energy_before) &&
             std::abs(*r.energy_after) < 2;
  s.energy_matters = r.energy_before && std::abs(*r.energy_before) >= kEnergyErrorWorthHalving;
  return s;
}

std::string verdict(const CaseResult& r) {
  if (!r.error.empty()) return "error: " + r.error.substr(0, 60);
  std::string v = r.effect + " @ " + (r.component.empty() ? "-" : r.component);
  if (!r.channel.empty()) v += " (" + r.channel + ")";
  for (const std::string& alike : r.indistinguishable) v += (&alike == &r.indistinguishable.front() ? "; alike: " : ", ") + alike;
  for (const std::string& more : r.later) v += "; then " + more;
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string proof_markdown(const std::vector<CaseFiles>& cases, const std::vector<CaseResult>& results) {
  std::ostringstream out;
  out << "# Proof of `lever diagnose`: concealed effects\n\n"
      << "| case | seed | effect | truth component | verdict | parameter errors | held-out energy error "
         "before/after % | wall s | CPU s |\n|---|---|---|---|---|---|---|---|---|\n";
  int effect_cases = 0, right_effect = 0, right_component = 0, right_parameters = 0, energy_cut = 0, errors = 0;
  int energy_cases = 0, energy_cut_there = 0, energy_under_2 = 0, in_set = 0;
  int null_cases = 0, null_named = 0, null_unexplained = 0, second_effect = 0;
  std::vector<double> seconds, cpu;
  std::map<std::string, std::pair<int, int>> per_effect;  // right top-1, cases
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Truth& t = cases[k].truth;
    const CaseResult& r = results[k];
    const Score s = score(t, r);
    const std::string truth_effect = t.effect + (t.channel.empty() ? "" : " (" + t.channel + ")");
    out << "| " << std::filesystem::path(cases[k].dir).filename().string() << " | " << cases[k].seed << " | "
        << truth_effect << " | " << (t.component.empty() ? "-" : t.component) << " | " << verdict(r) << " | "
        << s.parameter_text << " | " << fmt(r.energy_before) << " / " << fmt(r.energy_after) << " | "
        << fmt("%.1f", r.seconds) << " | " << fmt("%.1f", r.cpu_seconds) << " |\n";
    if (!r.error.empty()) ++errors;
    else seconds.push_back(r.seconds), cpu.push_back(r.cpu_seconds);
    if (t.effect == "none") {
      ++null_cases;
      if (r.error.empty() && r.effect == "unexplained") ++null_unexplained;
      else if (r.error.empty() && r.effect != "none") ++null_named;
      continue;
    }
    ++effect_cases;
    second_effect += !r.later.empty();
    right_effect += s.effect;
    in_set += s.effect_in_set;
    right_component += s.component;
    right_parameters += s.parameters;
    energy_cut += s.energy;
    energy_under_2 += r.energy_after && std::abs(*r.energy_after) < 2;
    energy_cases += s.energy_matters;
    energy_cut_there += s.energy_matters && s.energy;
    per_effect[t.effect].first += s.effect;
    per_effect[t.effect].second += 1;
  }
  out << "\n## Summary\n\n"
      << "- effect cases: " << effect_cases << "\n"
      << "  - right effect (top-1): " << share(right_effect, effect_cases) << "\n"
      << "  - right effect in the verdict's set of effects the data fit alike: " << share(in_set, effect_cases) << "\n"
      << "  - right component: " << share(right_component, effect_cases) << "\n"
      << "  - parameters within 15 % (T_on, T_off within 1 K; drag_torque c0 and c1): "
      << share(right_parameters, effect_cases) << "\n"
      << "  - held-out battery-energy error cut by >= 50 % and under 2 %: " << share(energy_cut, effect_cases) << "\n"
      << "    - of the cases whose held-out error was >= 1 % before: " << share(energy_cut_there, energy_cases) << "\n"
      << "    - held-out battery-energy error under 2 % after: " << share(energy_under_2, effect_cases) << "\n"
      << "  - a second effect named in a later round (each case conceals one): " << share(second_effect, effect_cases) << "\n"
      << "- null cases: " << null_cases << "\n"
      << "  - an effect named: " << share(null_named, null_cases) << "\n"
      << "  - unexplained: " << share(null_unexplained, null_cases) << "\n"
      << "- diagnosis errors (threw): " << errors << "\n"
      << "- wall time per case: median " << fmt("%.1f", median(seconds)) << " s, max "
      << fmt("%.1f", seconds.empty() ? 0.0 : *std::max_element(seconds.begin(), seconds.end())) << " s\n"
      << "- CPU time per case (its time on one core): median " << fmt("%.1f", median(cpu)) << " s, max "
      << fmt("%.1f", cpu.empty() ? 0.0 : *std::max_element(cpu.begin(), cpu.end())) << " s\n"
      << "\n| effect | right effect |\n|---|---|\n";
  for (const auto& [effect, n] : per_effect) out << "| " << effect << " | " << share(n.first, n.second) << " |\n";
  return out.str();
}

}  // namespace lever::concealed
