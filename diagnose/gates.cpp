#include "diagnose/gates.hpp"

#include <cmath>
#include <cstdio>

#include "diagnose/verdict_words.hpp"

namespace lever::diagnose {
namespace {

std::string format(const char* pattern, double a, double b = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

}  // namespace

InSampleVerdict judge_in_sample(const Candidate& candidate, const EffectFit& fit, const Residuals& calibrated_baseline,
                                const EffectSize& size, double delta_bic, int recordings) {
  if (fit.solver_failed) return {false, "the solver cannot run the model with it"};
  bool any = false;
  for (bool a : fit.active) any = any || a;
  if (!any) return {false, "the data ask for none of its parameters"};
  if (delta_bic > kGateSettings.delta_bic)
    return {false, format("delta BIC %.1f against the calibrated model, above %.0f: not enough evidence", delta_bic,
                          kGateSettings.delta_bic)};
  // as fitted: with the model's own parameters calibrated on both sides
  const std::vector<double> before = calibrated_baseline.rss_by_recording(recordings),
                            after = fit.calibrated.rss_by_recording(recordings);
  for (int r = 0; r < recordings; ++r) {
    if (after[r] < before[r]) continue;
    // A conditional effect inactive on a recording (a heater on a summer trip, a payload fitted
    // per recording left at 0 on one that carries none) may leave it within the slack the
    // held-out gate allows such a recording.
    const bool inactive = r < static_cast<int>(size.recording_share_pct.size()) &&
                          std::abs(size.recording_share_pct[r]) < kGateSettings.inactive_energy_pct;
    if (inactive && after[r] <= before[r] * (1.0 + kGateSettings.inactive_slack_pct / 100.0)) continue;
    return {false, format("it fits recording %.0f of the fitting set worse than the model as written", r + 1.0)};
  }
  for (std::size_t j = 0; j < candidate.parameters.size(); ++j) {
    const FreeParameter& p = candidate.parameters[j];
    if (!fit.active[j]) continue;
    const double tol = 1e-6 * p.step;
    const bool at_lower = std::abs(fit.values[j] - p.lower) < tol && p.lower != p.none;
    const bool at_upper = std::abs(fit.values[j] - p.upper) < tol && p.upper != p.none;
    if (at_lower || at_upper)
      return {false, p.name + " is pinned at the edge of its physical range: the effect cannot explain the mismatch"};
  }
  const std::string small = candidate.immaterial(fit.values, size);
  if (!small.empty()) return {false, "immaterial: " + small};
  if (size.after_other_effects && std::abs(size.energy_share_pct) < kGateSettings.later_energy_pct)
    return {false, format("after the effects found before it, moves the battery energy by %.2f %%, under %.0f %%",
                          size.energy_share_pct, kGateSettings.later_energy_pct)};
  return {true, format("delta BIC %.1f against the calibrated model", delta_bic)};
}

std::string judge_held_out(double gain_pct, std::optional<double> energy_before, std::optional<double> energy_after,
                           double inactive_share_pct, bool* passed) {
  *passed = false;
  if (std::abs(inactive_share_pct) < kGateSettings.inactive_energy_pct) {
    if (gain_pct < -kGateSettings.inactive_slack_pct)
      return format("held out: inactive there (%.2f %% of their energy), yet the residual ", inactive_share_pct) +
             residual_change_words(gain_pct);
    *passed = true;
    return format("passed the in-sample gates; inactive on the held-out recordings (%.2f %% of their energy), which "
                  "neither confirm nor contradict it",
                  inactive_share_pct);
  }
  if (gain_pct < kGateSettings.holdout_gain_pct)
    return "held out: the residual " + residual_change_words(gain_pct) +
           format(", where it must fall by %.0f %%", kGateSettings.holdout_gain_pct);
  if (energy_before && energy_after &&
      std::abs(*energy_after) > std::abs(*energy_before) + kGateSettings.energy_slack_pct)
    return format("held out: the battery-energy error grows from %.2f %% to %.2f %%", *energy_before, *energy_after);
  *passed = true;
  return format("passed all gates; held-out residual %.1f %% lower", gain_pct);
}

std::string verdict_without_effect(bool mismatch_flagged, const std::vector<CandidateResult>& candidates,
                                   const std::string& energy_off) {
  if (!mismatch_flagged && energy_off.empty())
    return "The model explains the recordings within their noise: no stretch is flagged, every recording's battery energy is "
           "within what its noise and the declared tolerances allow, and no candidate effect passes the gates.";
  std::string best;
  if (!candidates.empty())
    best = " The closest candidate, " + candidates.front().effect + " (" + candidates.front().component +
           "), failed: " + candidates.front().reason + ".";
  const std::string energy = energy_off.empty() ? "" : " " + energy_off + ".";
  if (!mismatch_flagged)
    return "No stretch is flagged, but the model does not explain the recordings' energy:" + energy +
           " Nothing in the library explains it well enough to pass the gates." + best;
  return "The recordings disagree with the model where the mismatch section says, but no candidate effect of the library "
         "explains it well enough to pass the gates." + energy + best;
}

std::string verdict_explanation(const Candidate& candidate, const CandidateResult& result, const HoldoutFigures& before,
                                const HoldoutFigures& after, const EffectEdit& inserted) {
  std::string text;
  if (!candidate.edit)
    text = "The recording's channel " + result.channel + " carries an offset (sensor_offset), the model is right:";
  else if (candidate.per_recording)
    text = "The recordings differ " + candidate.where + " (" + result.effect +
           ", fitted per recording; the held-out recordings keep the model as written):";
  else if (candidate.edit(std::vector<double>(candidate.parameters.size(), 0.0)).changed.size() > inserted.changed.size())
    text = "The model has " + candidate.where + " wrong (" + result.effect + "):";
  else
    text = "The model left out " + result.effect + " " + candidate.where + ":";
  for (const FittedParameter& p : result.parameters)
    if (p.fitted) text += " " + parameter_words(p) + ",";
  text.back() = '.';
  if (before.nrmse.empty()) return text + " No held-out recording confirms it.";
  if (before.energy_error_pct && after.energy_error_pct)
    text += format(" On the held-out recordings the battery-energy error goes from %.2f %% to %.2f %%", *before.energy_error_pct,
                   *after.energy_error_pct);
  else
    text += " On the held-out recordings";
  text += " and their weighted residual " + residual_change_words(result.holdout_gain_pct) + ".";
  return text;
}

}  // namespace lever::diagnose
