// Scoring one case of the proof against its truth (harness.hpp, Score).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bench/concealed/harness.hpp"

namespace lever::concealed {
namespace {

constexpr double kParameterTolerance = 0.15;  // relative
constexpr double kThresholdTolerance = 1.0;   // K, T_on and T_off
constexpr double kEnergyMatters = 2.0;        // [%] of a held-out recording's energy: the effect must be fixed there
constexpr double kEnergyLeft = 2.0;           // [%] held-out energy error allowed after

std::string fmt(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

bool is_threshold(const std::string& name) { return name == "T_on" || name == "T_off"; }

bool contains(const std::vector<std::string>& list, const std::string& x) {
  return std::find(list.begin(), list.end(), x) != list.end();
}

// The truth's parameters against the fitted ones of the same name, when the verdict is the truth's
// effect (in a set, the verdict's parameters are another effect's).
void score_parameters(const Truth& truth, const CaseResult& r, bool compare, Score& s) {
  s.parameters = compare && !truth.parameters.empty();
  std::string text;
  for (const auto& [name, value] : truth.parameters) {
    if (!compare) break;
    const auto fitted = r.parameters.find(name);
    if (fitted == r.parameters.end()) {
      s.parameters = false;
      text += name + " missing; ";
    } else if (is_threshold(name)) {
      const double error = fitted->second - value;
      s.parameters = s.parameters && std::abs(error) <= kThresholdTolerance;
      text += name + " " + fmt("%+.2f K", error) + "; ";
    } else {
      const double error = (fitted->second - value) / std::abs(value);
      s.parameters = s.parameters && std::abs(error) <= kParameterTolerance;
      text += name + " " + fmt("%+.1f %%", 100 * error) + "; ";
    }
  }
  if (text.size() >= 2) text.resize(text.size() - 2);
  s.parameter_text = text.empty() ? "-" : text;
}

}  // namespace

Score score(const CaseFiles& c, const CaseResult& r) {
  const Truth& t = c.truth;
  Score s;
  const bool ran = r.error.empty();
  for (const RecordingInfo& rec : c.recordings) {
    const double moved = 100 * std::abs(rec.moved_share());
    (rec.held_out ? s.moved_holdout_pct : s.moved_fit_pct) = std::max(rec.held_out ? s.moved_holdout_pct : s.moved_fit_pct, moved);
    if (!rec.held_out || !ran) continue;
    const auto e = r.holdout_energy.find(std::filesystem::path(rec.path).filename().string());
    if (e == r.holdout_energy.end() || std::isnan(e->second.second)) continue;
    s.energy_after_pct = std::max(s.energy_after_pct.value_or(0.0), std::abs(e->second.second));
  }
  if (!s.energy_after_pct && ran && r.energy_after) s.energy_after_pct = std::abs(*r.energy_after);
  s.energy_matters = s.moved_holdout_pct >= kEnergyMatters;
  s.energy_ok = s.energy_after_pct && *s.energy_after_pct < kEnergyLeft;
  s.detected = ran && r.effect != "none";
  if (t.effect == "none") {
    s.null_unexplained = ran && r.effect == "unexplained";
    s.false_positive = ran && r.effect != "none" && r.effect != "unexplained";
    s.parameter_text = "-";
    return s;
  }
  s.component = ran && r.component == t.component;
  if (t.in_library) {
    s.top1 = ran && r.effect == t.effect && r.channel == t.channel;
    bool in_set = false;
    for (const std::string& alike : r.indistinguishable) in_set = in_set || alike.substr(0, alike.find('@')) == t.effect;
    s.named = s.top1 || (ran && in_set);
  } else {
    s.template_name = ran && contains(template_names(), r.effect);
    s.named = ran && !s.template_name && r.effect != "none" && r.effect != "unexplained" && s.component;
  }
  score_parameters(t, r, t.in_library ? s.top1 : s.named, s);
  return s;
}

}  // namespace lever::concealed
