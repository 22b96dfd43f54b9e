// The gates of `lever diagnose` that keep it from inventing an effect (docs/diagnose.md, "The
// gates"), and the plain words of its verdict.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "diagnose/candidates.hpp"
#include "diagnose/diagnosis.hpp"
#include "diagnose/effect_fit.hpp"

namespace lever::diagnose {

struct GateSettings {
  double delta_bic = -10.0;          // at most this (very strong evidence on the effective-sample BIC)
  double holdout_gain_pct = 10.0;    // at least this reduction of the held-out weighted squared residual
  double energy_slack_pct = 0.25;    // the held-out |energy error| may not grow by more than this
  // A conditional effect (a load set by a temperature) that draws less than this share of the
  // held-out battery energy is inactive there: those recordings can neither confirm nor refute
  // it, and it passes if it leaves their residual within inactive_slack_pct of where it was.
  double inactive_energy_pct = 1.0;
  double inactive_slack_pct = 1.0;
  // Once an effect is in, a further one must be new physics that moves energy, not a parameter
  // nudged to soak up what the first left: on single-effect cases a motor's loss level, barely
  // used, was named second in 4 of 40 without this.
  double later_energy_pct = 1.0;
  double indistinguishable_bic = 6.0;  // passed candidates within this of the best are reported with it
  int max_iterations = 4;            // Gauss-Newton iterations after the linear step
  double screen_fraction = 0.005;    // a linear step lowering the calibrated residual by less is not simulated
};
inline constexpr GateSettings kGateSettings{};

struct InSampleVerdict {
  bool passed = false;
  std::string reason;
};

// BIC against the calibrated model (`delta_bic`), every fitting recording improved (the fit's
// calibrated residual against `calibrated_baseline`), parameters inside their physical range, material.
InSampleVerdict judge_in_sample(const Candidate& candidate, const EffectFit& fit, const Residuals& calibrated_baseline,
                                const EffectSize& size, double delta_bic, int recordings);

// The held-out gate; sets *passed and returns the reason. `inactive_share_pct`: for a
// conditional effect, the share of the held-out battery energy it moves (else NaN).
std::string judge_held_out(double gain_pct, std::optional<double> energy_before, std::optional<double> energy_after,
                           double inactive_share_pct, bool* passed);

// `energy_off`: energy_beyond_noise (energy_check.hpp), "" when every recording's energy passes.
std::string verdict_without_effect(bool mismatch_flagged, const std::vector<CandidateResult>& candidates,
                                   const std::string& energy_off = "");
// `inserted`: the effects found in earlier rounds, whose edit a refitting candidate's includes;
// whether the effect changes the model's parameters or adds what it left out is its own part's.
std::string verdict_explanation(const Candidate& candidate, const CandidateResult& result, const HoldoutFigures& before,
                                const HoldoutFigures& after, const EffectEdit& inserted);

}  // namespace lever::diagnose
