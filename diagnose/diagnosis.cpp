#include "diagnose/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>

#include "core/error.hpp"
#include "diagnose/box_least_squares.hpp"
#include "diagnose/candidates.hpp"
#include "diagnose/channel_weights.hpp"
#include "diagnose/declared_tolerance.hpp"
#include "diagnose/diagnosis_figures.hpp"
#include "diagnose/effect_fit.hpp"
#include "diagnose/energy_check.hpp"
#include "diagnose/evidence.hpp"
#include "diagnose/gates.hpp"
#include "diagnose/joint_candidate.hpp"
#include "diagnose/mismatch_component.hpp"
#include "diagnose/recording_set.hpp"
#include "diagnose/separation.hpp"
#include "diagnose/signal_error.hpp"
#include "diagnose/start_columns.hpp"
#include "diagnose/switching_thresholds.hpp"
#include "diagnose/verdict_words.hpp"

namespace lever::diagnose {
namespace {

constexpr double kThresholdResolution = 0.25;  // [K] the grid switching_thresholds starts from
constexpr int kMaxEffects = 4;                 // rounds of diagnose-insert-diagnose

std::vector<FittedParameter> reported(const Candidate& c, const EffectFit& fit) {
  std::vector<FittedParameter> out;
  for (std::size_t j = 0; j < c.parameters.size(); ++j)
    out.push_back({c.parameters[j].name, c.parameters[j].unit, fit.values[j], fit.sigma[j], bool(fit.active[j])});
  return out;
}

// Context channels every fitting recording has.
std::vector<std::string> shared_context(const RecordingSet& fitting) {
  std::vector<std::string> names;
  for (const RecordingColumn& c : fitting.recordings().front().context) {
    bool everywhere = true;
    for (const Recording& r : fitting.recordings()) everywhere = everywhere && r.find_context(c.name);
    if (everywhere) names.push_back(c.name);
  }
  return names;
}

std::vector<std::string> recording_files(const RecordingSet& set) {
  std::vector<std::string> files;
  for (const Recording& r : set.recordings()) files.push_back(r.file);
  return files;
}

// The energy an inserted effect draws or dissipates over each recording: the integral of the
// power its own instances draw (P_elec, P_loss), else the battery energy it changes (simulated_battery_energy).
std::map<std::string, double> effect_energy(const EffectEdit& own, const std::vector<SimulatedRecording>& with,
                                            const std::vector<SimulatedRecording>& without) {
  std::map<std::string, double> out;
  for (std::size_t r = 0; r < with.size(); ++r) {
    const SimulatedRecording& run = with[r];
    const auto integral = [&](const std::vector<double>& p) { return time_integral(run.recording.time, p); };
    std::optional<double> drawn;
    for (const AddedInstance& a : own.added)
      for (const char* power : {".P_elec", ".P_loss"})
        if (auto p = run.context.find(a.name + power); p != run.context.end()) {
          drawn = drawn.value_or(0.0) + integral(p->second);
          break;
        }
    if (!drawn && r < without.size()) drawn = simulated_battery_energy(run) - simulated_battery_energy(without[r]);
    out[run.path] = drawn.value_or(NAN);  // by path as given: two trip.csv in two folders stay two
  }
  return out;
}

// The held-out gain, %, over every channel, or at a shaft as recorded (`split`) over the channels
// the effect moves on the fitting recordings (moved_channels): there a payload moves the torque
// alone, and the pack's channels, which it cannot change, would only dilute it. Not for a model
// simulated whole: there every channel sees every effect, and on the Volt's concealed cases the
// rule let a later round invent one more.
double held_out_gain_pct(const Residuals& fit_before, const Residuals& fit_after, const Residuals& hold_before,
                         const Residuals& hold_after, bool split) {
  const std::vector<std::string> moved = split ? moved_channels(fit_before, fit_after) : std::vector<std::string>{};
  const auto sum = [&](const Residuals& r) { return moved.empty() ? r.rss() : only_channels(r, moved).rss(); };
  return 100.0 * (1.0 - sum(hold_after) / std::max(sum(hold_before), 1e-300));
}

// What a round's winner leaves for the next: itself as fitted, and the earlier effects refitted with it.
struct RoundWinner {
  std::optional<FittedEffect> effect;
  std::vector<std::vector<double>> earlier_values;
  std::vector<std::vector<FittedParameter>> earlier_parameters;
  std::vector<std::map<std::string, double>> earlier_energy;  // where their own instances draw it
};

// One round of the diagnosis: the recordings against the model with the effects found in earlier
// rounds already in it, every candidate not among them tried (jointly with them, joint_candidate.hpp).
Diagnosis diagnose_round(const DiagnoseRequest& request, const RecordingSet& fitting, const RecordingSet& holdout,
                         const std::vector<FittedEffect>& earlier, RoundWinner* winner) {
  Diagnosis d;
  const EffectEdit inserted = inserted_edit(earlier);
  int done = 0, total = 0;
  auto tick = [&](const std::string& what) {
    ++done;
    if (request.progress) request.progress(done, std::max(total, done), what);
  };

  const std::vector<SimulatedRecording> base_runs = fitting.simulate(inserted);
  const std::vector<SimulatedRecording> hold_runs = holdout.simulate(inserted);
  for (const SimulatedRecording& run : base_runs) {
    d.baselines.push_back(run_baseline(run));
    for (const StartOverride& s : fitting.inferred_starts()[d.baselines.size() - 1]) {
      char text[128];
      std::snprintf(text, sizeof text, "%s.%s = %.4g (from the voltage)", s.instance.c_str(), s.parameter.c_str(), s.value);
      d.baselines.back().started.push_back(text);
    }
    d.mismatches.push_back(locate_mismatch(run));
    std::vector<SignalMismatch> flagged;
    for (const SignalMismatch& s : d.mismatches.back().signals)
      if (!s.windows.empty()) flagged.push_back(s);
    const ComponentAttribution a = attribute_component(run, flagged);
    d.mismatches.back().component = a.component;
    if (!a.evidence.empty()) d.mismatches.back().evidence.push_back(a.evidence);
  }
  // With the effects found so far in, a model that no longer disagrees anywhere is done: another
  // round would only fit noise (and cost a full search).
  const bool any_flagged = std::any_of(d.mismatches.begin(), d.mismatches.end(), [](const Mismatch& m) {
    return std::any_of(m.signals.begin(), m.signals.end(), [](const SignalMismatch& s) { return !s.windows.empty(); });
  });
  if (!earlier.empty() && !any_flagged) {
    d.verdict.effect = "none";
    d.verdict.explanation = "With the effects found inserted, no stretch of any fitting recording is flagged any more "
                            "(each recording's energy before and after is listed with them).";
    return d;
  }
  const bool split = std::any_of(base_runs.begin(), base_runs.end(),
                                 [](const SimulatedRecording& run) { return !run.recorded_shafts.empty(); });
  const ChannelSigma sigma = channel_sigma(base_runs, d.mismatches);
  const Residuals baseline = weighted_residuals(base_runs, sigma);
  const Residuals hold_baseline = weighted_residuals(hold_runs, sigma);
  const double base_energy = simulated_battery_energy(base_runs);
  std::vector<double> recording_energy;  // each fitting recording's, for conditional effects' shares
  for (const SimulatedRecording& run : base_runs) recording_energy.push_back(simulated_battery_energy(run));
  EffectSize size;
  size.after_other_effects = !earlier.empty();
  size.coldest_temperature = INFINITY, size.warmest_temperature = -INFINITY;
  for (const SimulatedRecording& run : base_runs)
    if (auto T = run.context.find(run.roles.battery_T()); T != run.context.end())
      for (double x : T->second) size.coldest_temperature = std::min(size.coldest_temperature, x),
                                 size.warmest_temperature = std::max(size.warmest_temperature, x);

  const DeclaredTolerances declared = declared_tolerances(fitting.model_path(), *base_runs.front().model);
  std::vector<Candidate> library =
      candidate_library(*base_runs.front().model, offset_channels(base_runs, d.mismatches), shared_context(fitting),
                        recording_files(fitting), !holdout.empty(), declared);
  // an effect found before is in the model now; the others are fitted together with them
  library.erase(std::remove_if(library.begin(), library.end(),
                               [&](const Candidate& c) {
                                 return std::any_of(earlier.begin(), earlier.end(), [&](const FittedEffect& f) {
                                   return f.candidate.effect == c.effect && f.candidate.component == c.component;
                                 });
                               }),
                library.end());
  const std::vector<Candidate> templates = library;
  for (Candidate& c : library) c = refitting_earlier(c, earlier);
  for (const Candidate& c : library)
    if (c.edit) total += static_cast<int>(c.parameters.size()) + 3;
  // The evidence over the moved channels (delta_bic) is checked by the held-out gain over the same
  // channels; with no held-out recording it stays pooled. Fitted on both real trips and none held
  // out, it let a regeneration cap judged by the torque alone in, and the motors' loss level after
  // it, which refitted the heater to 3.83 MJ (+21 %) and gave the summer trip 0.33 MJ of cooling.
  const bool moved_evidence = split && !holdout.empty();
  const FitSetup setup{fitting, sigma, base_runs, baseline, tick, moved_evidence};

  struct Scored {
    Candidate candidate;
    EffectFit fit;
    CandidateResult result = {};
    std::vector<SimulatedRecording> hold_runs = {};
    bool in_sample = false;  // passed the in-sample gates
    const Candidate* source = nullptr;  // its entry of `library`
  };
  // Sensitivities of every candidate at the model as written (thermostatic ones at their thresholds).
  struct Prepared {
    const Candidate* candidate;
    std::vector<double> start;
    std::vector<std::vector<double>> columns;
  };
  std::vector<Prepared> prepared;
  for (const Candidate& c : library) {
    std::vector<double> start;
    for (const FreeParameter& p : c.parameters) start.push_back(p.none);
    if (c.switching_thresholds) {
      const SwitchingFit s = switching_thresholds(base_runs, c.component);
      if (!s.found) continue;
      start[1] = s.T_on, start[2] = s.T_off;
    }
    prepared.push_back({&c, start, sensitivities(setup, c, start)});
  }
  // Each recording's inferred start, free in every fit and on the held-out recordings alike.
  const std::vector<std::vector<double>> fit_starts = start_columns(fitting, inserted, baseline, sigma);
  const std::vector<std::vector<double>> hold_starts =
      holdout.empty() ? std::vector<std::vector<double>>{} : start_columns(holdout, inserted, hold_baseline, sigma);
  // The model's own parameters within their tolerance: what every candidate is judged against.
  // `owners` (when given) receives each column's candidate (null for a start).
  auto calibration_without = [&](const Candidate* own, std::vector<const Candidate*>* owners = nullptr) {
    Calibration cal;
    for (const std::vector<double>& column : fit_starts) {
      cal.columns.push_back(&column);
      cal.lo.push_back(-kStartRange / kStartStep), cal.hi.push_back(kStartRange / kStartStep);
      cal.fitted.push_back(true);
      if (owners) owners->push_back(nullptr);
    }
    for (const Prepared& p : prepared)
      for (std::size_t j = 0; j < p.candidate->parameters.size(); ++j) {
        const FreeParameter& f = p.candidate->parameters[j];
        if (!f.calibrates || p.candidate == own || p.columns[j].empty()) continue;
        if (owners) owners->push_back(p.candidate);
        // a declared tolerance (a level the model does not know) is free in every fit as well
        const double tolerance = f.tolerance > 0 ? f.tolerance : kParameterTolerance * std::abs(f.none);
        cal.columns.push_back(&p.columns[j]);
        cal.lo.push_back(-tolerance / f.step);
        cal.hi.push_back(tolerance / f.step);
        cal.fitted.push_back(f.tolerance > 0);
      }
    return cal;
  };
  Residuals calibrated_baseline = baseline;
  calibrated_baseline.r = calibration_without(nullptr).calibrated(baseline.r);
  // A model parameter the calibration pins at the edge of its tolerance is needed farther off than
  // the model is trusted to be: a finding (road_load_error, mass_error, ...), not a free
  // correction. Its candidate is judged against the model calibrated without it; immaterial
  // within the tolerance, it is named only for a change beyond it. (Judged with itself free
  // within 5 %, a 3.5 % road-load change left nothing to pass the gate.)
  std::vector<const Candidate*> pinned;
  {
    std::vector<const Candidate*> owners;
    const Calibration all = calibration_without(nullptr, &owners);
    const BoxSolution at = box_least_squares(baseline.r, all.columns, all.lo, all.hi);
    for (std::size_t k = 0; k < owners.size() && k < at.x.size(); ++k)
      if (owners[k] && (at.x[k] >= all.hi[k] * (1 - 1e-6) || at.x[k] <= all.lo[k] * (1 - 1e-6))) pinned.push_back(owners[k]);
  }
  auto reference_of = [&](const Candidate* source) {
    if (std::find(pinned.begin(), pinned.end(), source) == pinned.end()) return calibrated_baseline;
    Residuals r = baseline;
    r.r = calibration_without(source).calibrated(baseline.r);
    return r;
  };
  // What the model does not know (a declared tolerance) it knows no better on the held-out
  // recordings: the same columns there, free before and after (analytic for an offset, one
  // evaluation of the held-out set else).
  struct HeldOutColumn {
    const Candidate* candidate;
    std::vector<double> column;
    double lo, hi;
  };
  std::vector<HeldOutColumn> held_out_columns;
  for (const Prepared& p : prepared)
    for (std::size_t j = 0; j < p.candidate->parameters.size() && !holdout.empty(); ++j) {
      const FreeParameter& f = p.candidate->parameters[j];
      if (!f.calibrates || !(f.tolerance > 0) || p.columns[j].empty()) continue;
      std::vector<double> values = p.start;
      values[j] += f.step;
      Residuals moved;
      try {
        moved = p.candidate->edit ? weighted_residuals(holdout.simulate(p.candidate->edit(values)), sigma)
                                  : weighted_residuals(hold_runs, sigma, p.candidate->channel, values[0]);
      } catch (const SolverError&) {
        continue;  // no column: that calibration stays at the model as written there
      }
      if (moved.r.size() != hold_baseline.r.size()) continue;
      std::vector<double> column(moved.r.size());
      for (std::size_t k = 0; k < column.size(); ++k) column[k] = moved.r[k] - hold_baseline.r[k];
      held_out_columns.push_back({p.candidate, std::move(column), -f.tolerance / f.step, f.tolerance / f.step});
    }
  auto held_out_calibrated = [&](const Residuals& r, const Candidate* own) {
    Calibration cal;
    for (const std::vector<double>& column : hold_starts)
      cal.columns.push_back(&column), cal.lo.push_back(-kStartRange / kStartStep), cal.hi.push_back(kStartRange / kStartStep);
    for (const HeldOutColumn& h : held_out_columns)
      if (h.candidate != own) cal.columns.push_back(&h.column), cal.lo.push_back(h.lo), cal.hi.push_back(h.hi);
    Residuals out = r;
    out.r = cal.calibrated(r.r);
    return out;
  };

  // What a fit earns: its figures and the in-sample gates.
  auto judge = [&](Scored& s) {
    const Candidate& c = s.candidate;
    if (c.switching_thresholds)
      for (int j : {1, 2})
        if (!std::isnan(s.fit.sigma[j])) s.fit.sigma[j] = std::max(s.fit.sigma[j], kThresholdResolution);
    CandidateResult& r = s.result;
    r = CandidateResult{};
    r.effect = c.effect, r.component = c.component, r.channel = c.channel;
    r.parameters = reported(c, s.fit);
    int k = 0;
    for (bool a : s.fit.active) k += a;
    r.delta_bic = delta_bic(baseline, s.fit.residuals, k, moved_evidence);
    // Ranked (and shown) against the model calibrated with every parameter within its tolerance;
    // a parameter pinned there passes the evidence gate against the model calibrated without it.
    // Ranked so too, a road load at its edge took a concealed constant load's place (F0 272 N).
    const Residuals reference = reference_of(s.source);
    r.delta_bic_calibrated = delta_bic(calibrated_baseline, s.fit.calibrated, k, moved_evidence);
    const double gate_bic = delta_bic(reference, s.fit.calibrated, k, moved_evidence);
    for (std::size_t j = 0; j < c.parameters.size(); ++j)
      if (c.parameters[j].prior > 0 && s.fit.active[j])
        r.prior_penalty += std::pow((s.fit.values[j] - c.parameters[j].none) / c.parameters[j].prior, 2);
    size.energy_share_pct = c.edit ? 100.0 * (simulated_battery_energy(s.fit.runs) - base_energy) / std::abs(base_energy) : 0.0;
    r.energy_share_pct = size.energy_share_pct;
    size.recording_share_pct.clear();
    if (c.conditional && c.edit)
      for (std::size_t k = 0; k < base_runs.size(); ++k) {
        const double e = recording_energy[k];
        size.recording_share_pct.push_back(e != 0.0 ? 100.0 * (simulated_battery_energy(s.fit.runs[k]) - e) / std::abs(e) : 0.0);
      }
    const InSampleVerdict in = judge_in_sample(c, s.fit, reference, size, gate_bic, static_cast<int>(base_runs.size()));
    r.reason = in.reason;
    if (std::find(pinned.begin(), pinned.end(), s.source) != pinned.end())
      r.reason += " (its parameter sits at the edge of the model's tolerance: judged as a finding, against the model calibrated without it)";
    s.in_sample = in.passed;
  };
  // ranked as fitted: against the calibrated model
  const auto score = [](const Scored& s) { return s.result.delta_bic_calibrated + s.result.prior_penalty; };
  std::vector<Scored> scored;
  for (const Prepared& p : prepared) {
    const Candidate& c = *p.candidate;
    Scored s{c, fit_effect(setup, c, p.columns, p.start, calibration_without(&c), calibrated_baseline,
                           kGateSettings.screen_fraction, kGateSettings.max_iterations)};
    s.source = &c;
    judge(s);
    scored.push_back(std::move(s));
  }
  // The front runner once more from a seeded start (fits of several parameters may have more
  // than one minimum), before the held-out gate sees it.
  Scored* front = nullptr;
  for (Scored& s : scored)
    if (s.in_sample && (!front || score(s) < score(*front))) front = &s;
  if (front) {
    front->fit = restart_fit(setup, front->candidate, front->fit, calibration_without(front->source), request.seed,
                             kGateSettings.max_iterations);
    judge(*front);
  }
  for (Scored& s : scored) {
    const Candidate& c = s.candidate;
    CandidateResult& r = s.result;
    if (!s.in_sample) continue;
    if (holdout.empty()) {
      r.passed = true;
      r.reason = "passed; no held-out recording to confirm it";
      continue;
    }
    // the held-out gate: the fitted effect, unchanged, on recordings it never saw
    const double offset = c.edit ? 0.0 : s.fit.values[0];
    if (c.edit) {
      const EffectEdit edit = c.edit(s.fit.values);
      try {
        s.hold_runs = holdout.simulate(edit);
      } catch (const SolverError& e) {
        const std::string what = e.what();
        r.reason = "held out: the solver cannot run the model with it (" + what.substr(0, what.find('\n')) + ")";
        continue;
      }
      tick(c.effect + " held out");
    } else {
      s.hold_runs = hold_runs;
    }
    const Residuals after = weighted_residuals(s.hold_runs, sigma, c.channel, offset);
    const HoldoutFigures before_f = figures(hold_runs), after_f = figures(s.hold_runs, c.channel, offset);
    const double hold_energy = simulated_battery_energy(hold_runs);
    const double inactive_share = c.conditional && hold_energy != 0.0
                                      ? 100.0 * (simulated_battery_energy(s.hold_runs) - hold_energy) / std::abs(hold_energy)
                                      : NAN;
    // An effect inactive there is checked for leaving them as they were, against their own
    // residual: calibrated, a held-out log the model fits to its noise leaves the solver's scatter
    // as a share of almost nothing (a generated summer log: +1.6 % for a heater that is off).
    const bool inactive = std::abs(inactive_share) < kGateSettings.inactive_energy_pct;
    // In the first round the gain is the effect's own: over the channels it moves (a current
    // offset fitted to 0.5 % of its size lowered the held-out residual over every channel by 3-7 %,
    // the slow voltage and SOC diluting what the current showed). Later rounds keep every channel
    // of a model simulated whole: there the rule let a round invent one more effect.
    // Effects the fitting recordings cannot tell apart are then compared by the gain over one
    // channel set for all, every channel (at a shaft as recorded, each one's own as before).
    const bool own_channels = split || earlier.empty();
    const auto gain_over = [&](bool own) {
      return inactive ? held_out_gain_pct(baseline, s.fit.residuals, hold_baseline, after, own)
                      : held_out_gain_pct(baseline, s.fit.residuals, held_out_calibrated(hold_baseline, &c),
                                          held_out_calibrated(after, &c), own);
    };
    r.holdout_gain_pct = gain_over(own_channels);
    r.holdout_rank_gain_pct = own_channels == split ? r.holdout_gain_pct : gain_over(split);
    r.reason = judge_held_out(r.holdout_gain_pct, before_f.energy_error_pct, after_f.energy_error_pct, inactive_share, &r.passed);
  }
  std::stable_sort(scored.begin(), scored.end(), [&](const Scored& a, const Scored& b) {
    if (a.result.passed != b.result.passed) return a.result.passed;
    return score(a) < score(b);
  });
  // Among effects the fitting recordings cannot tell apart (within the indistinguishable window
  // of the best), the held-out recordings decide: the effect that predicts them best leads. Each
  // effect competes with its best-ranked placement only: where an effect sits (one motor's
  // shaft or the other's) the held-out gain, nearly equal, would decide by noise.
  const auto alike = [&](const Scored& s) {
    return s.result.passed && score(s) - score(scored.front()) < kGateSettings.indistinguishable_bic;
  };
  if (!scored.empty() && scored.front().result.passed && !holdout.empty()) {
    std::size_t lead = 0;
    std::vector<std::string> seen{scored.front().result.effect};
    for (std::size_t k = 1; k < scored.size() && alike(scored[k]); ++k) {
      if (std::find(seen.begin(), seen.end(), scored[k].result.effect) != seen.end()) continue;
      seen.push_back(scored[k].result.effect);
      if (scored[k].result.holdout_rank_gain_pct > scored[lead].result.holdout_rank_gain_pct) lead = k;
    }
    std::rotate(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(lead),
                scored.begin() + static_cast<std::ptrdiff_t>(lead) + 1);
  }
  for (const Scored& s : scored) d.candidates.push_back(s.result);

  d.holdout_before = figures(hold_runs);
  for (std::size_t r = 0; r < base_runs.size(); ++r) d.traces.push_back(traces_of(base_runs[r], false, d.mismatches[r].time_windows));
  for (const SimulatedRecording& run : hold_runs) d.traces.push_back(traces_of(run, true, {}));

  const bool flagged = mismatch_after_calibration(base_runs, calibrated_baseline, sigma);
  // The energy each recording leaves once the model's own parameters are calibrated, against its noise.
  const std::vector<EnergyCheck> fit_checks = energy_checks(base_runs, baseline, calibrated_baseline, sigma);
  const std::vector<EnergyCheck> hold_checks =
      energy_checks(hold_runs, hold_baseline, held_out_calibrated(hold_baseline, nullptr), sigma);
  for (std::size_t r = 0; r < base_runs.size(); ++r)
    d.recordings.push_back({false, replay_of(base_runs[r], fitting.inferred_starts()[r]), {}, {}, fit_checks[r].allowed_pct});
  for (std::size_t r = 0; r < hold_runs.size(); ++r)
    d.recordings.push_back({true, replay_of(hold_runs[r], holdout.inferred_starts()[r]), {}, {}, hold_checks[r].allowed_pct});
  // Judged on the fitting recordings, where the model's every parameter is calibrated within its
  // tolerance; a held-out one has only its declared levels free there, and a null case's 1-3 %
  // parameter errors left one 1.15 % off (shown beside what its noise allows, not judged).
  const std::string energy_off = energy_beyond_noise(fit_checks);
  if (scored.empty() || !scored.front().result.passed) {
    d.verdict.effect = flagged || !energy_off.empty() ? "unexplained" : "none";
    d.verdict.explanation = verdict_without_effect(flagged, d.candidates, energy_off);
    d.holdout_after = d.holdout_before;
  } else {
    const Scored& w = scored.front();
    const Candidate& own = *std::find_if(templates.begin(), templates.end(), [&](const Candidate& c) {
      return c.effect == w.candidate.effect && c.component == w.candidate.component && c.channel == w.candidate.channel;
    });
    d.verdict.effect = w.result.effect;
    d.verdict.component = w.result.component;
    d.verdict.channel = w.result.channel;
    d.verdict.parameters.assign(w.result.parameters.begin(), w.result.parameters.begin() + static_cast<std::ptrdiff_t>(own.parameters.size()));
    winner->effect = FittedEffect{own, std::vector<double>(w.fit.values.begin(), w.fit.values.begin() + static_cast<std::ptrdiff_t>(own.parameters.size()))};
    std::size_t at = own.parameters.size();
    for (std::size_t k = 0; k < earlier.size(); ++k) {
      winner->earlier_values.push_back(earlier_values(own, earlier, k, w.fit.values));
      const std::size_t n = earlier[k].candidate.parameters.size();
      winner->earlier_parameters.emplace_back(w.result.parameters.begin() + static_cast<std::ptrdiff_t>(at),
                                              w.result.parameters.begin() + static_cast<std::ptrdiff_t>(at + n));
      at += n;
      if (!earlier[k].candidate.edit) {
        winner->earlier_energy.emplace_back();
        continue;
      }
      const EffectEdit refit = earlier[k].candidate.edit(winner->earlier_values.back());
      std::map<std::string, double> energy = effect_energy(refit, w.fit.runs, {});
      for (const auto& [file, e] : effect_energy(refit, w.hold_runs, {})) energy[file] = e;
      winner->earlier_energy.push_back(energy);
    }
    const double best = std::min(score(w), scored.size() > 1 ? score(scored[1]) : score(w));
    // The set the data cannot separate, and for the first few what would: the recorded channel
    // and recording where their fits differ most, and the signal no recording measures that would.
    const auto name_of = [](const CandidateResult& r) { return r.effect + "@" + (r.channel.empty() ? r.component : r.channel); };
    const auto all_runs = [](const Scored& s) {
      std::vector<SimulatedRecording> runs = s.fit.runs;
      runs.insert(runs.end(), s.hold_runs.begin(), s.hold_runs.end());
      return runs;
    };
    const std::vector<SimulatedRecording> winner_runs = all_runs(w);
    for (std::size_t k = 1; k < scored.size(); ++k) {
      if (!(scored[k].result.passed && score(scored[k]) - best < kGateSettings.indistinguishable_bic)) continue;
      d.verdict.indistinguishable.push_back(name_of(scored[k].result));
      if (d.verdict.separations.size() >= 3) continue;
      const std::vector<SimulatedRecording> other_runs = all_runs(scored[k]);
      const FittedRuns a{name_of(w.result), &winner_runs, w.result.channel, w.candidate.edit ? 0.0 : w.fit.values[0]};
      const FittedRuns b{name_of(scored[k].result), &other_runs, scored[k].result.channel,
                         scored[k].candidate.edit ? 0.0 : scored[k].fit.values[0]};
      d.verdict.separations.push_back(separation_words(a.name, b.name, separate(a, b, sigma)));
    }
    const double offset = w.candidate.edit ? 0.0 : w.fit.values[0];
    d.holdout_after = figures(w.hold_runs.empty() ? hold_runs : w.hold_runs, w.result.channel, offset);
    d.verdict.explanation = verdict_explanation(w.candidate, w.result, d.holdout_before, d.holdout_after, inserted);
    d.verdict.why = why_it_won(d.candidates);
    for (std::size_t r = 0; r < base_runs.size(); ++r) set_after(d.traces[r], w.fit.runs[r], w.result.channel, offset);
    for (std::size_t r = 0; r < w.hold_runs.size(); ++r)
      set_after(d.traces[base_runs.size() + r], w.hold_runs[r], w.result.channel, offset);
    d.revised_edit = w.candidate.edit ? w.candidate.edit(w.fit.values) : inserted;
    d.revised_where = w.candidate.where;
    FoundEffect f{d.verdict, w.result, d.holdout_before, d.holdout_after, {}, ""};
    if (w.candidate.edit) {
      EffectEdit own;  // what this round added, without the earlier effects
      const EffectEdit all = w.candidate.edit(w.fit.values);
      own.added.assign(all.added.begin() + static_cast<std::ptrdiff_t>(inserted.added.size()), all.added.end());
      // A parameter change (a payload) has no instance of its own: its energy is the battery
      // energy it changes against the earlier effects as refitted beside it, not as they stood
      // before this round (a heater giving back what the payload now explains is not the payload's).
      std::vector<SimulatedRecording> fit_without = base_runs, hold_without = hold_runs;
      if (own.added.empty() && !earlier.empty()) {
        std::vector<FittedEffect> refitted = earlier;
        for (std::size_t k = 0; k < refitted.size(); ++k) refitted[k].values = winner->earlier_values[k];
        const EffectEdit earlier_only = inserted_edit(refitted);
        try {
          fit_without = fitting.simulate(earlier_only);
          hold_without = holdout.simulate(earlier_only);
        } catch (const SolverError&) {
          fit_without.clear(), hold_without.clear();  // unknown: reported as NaN
        }
      }
      f.energy_J = effect_energy(own, w.fit.runs, fit_without);
      for (const auto& [file, e] : effect_energy(own, w.hold_runs, hold_without)) f.energy_J[file] = e;
    }
    f.where = w.candidate.where;
    d.found.push_back(std::move(f));
  }
  return d;
}

// Every recording replayed on the revised netlist as DIR/model_revised.toml will hold it (the
// same variant text, its base named by its absolute path), exactly as `lever simulate
// model_revised.toml --replay` drives it: the after figure is the replay's, by construction.
void replay_revised(const DiagnoseRequest& request, Diagnosis& d) {
  namespace fs = std::filesystem;
  // a sensor offset alone leaves the model as written: nothing to replay (the after figures read
  // the channel through the offset, which no netlist carries)
  if (d.revised_edit.added.empty() && d.revised_edit.changed.empty() && d.revised_edit.removed.empty()) return;
  std::random_device entropy;
  const fs::path variant = fs::temp_directory_path() / ("lever_revised_" + std::to_string(entropy()) + ".toml");
  {
    std::ofstream out(variant);
    out << effect_variant_text(d.revised_edit, fs::absolute(request.model).string(), {"replayed by lever diagnose"});
  }
  try {
    for (RecordingFigures& r : d.recordings) r.after = replay_recording(variant.string(), r.before.recording, request.map);
  } catch (...) {
    fs::remove(variant);
    throw;
  }
  fs::remove(variant);
  for (RecordingFigures& r : d.recordings) {
    double sum = 0.0;
    bool any = false;
    for (const FoundEffect& f : d.found)
      if (auto e = f.energy_J.find(r.before.recording); e != f.energy_J.end() && std::isfinite(e->second)) sum += e->second, any = true;
    if (any) r.effect_energy_J = sum;
  }
}

}  // namespace

Diagnosis run_diagnosis(const DiagnoseRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const RecordingSet fitting(request.model, request.recordings, request.map);
  const RecordingSet holdout(request.model, request.holdouts, request.map);
  // The first round is the diagnosis of the model as written; each effect it names is inserted
  // and the recordings diagnosed again, until no candidate passes the gates.
  RoundWinner first;
  Diagnosis d = diagnose_round(request, fitting, holdout, {}, &first);
  d.remaining = d.verdict;
  d.remaining_candidates = d.candidates;
  std::vector<FittedEffect> effects;
  if (first.effect) effects.push_back(*first.effect);
  // A sensor offset ends the search: it corrects a measurement, and the model was right.
  while (!d.found.empty() && d.found.back().evidence.channel.empty() && static_cast<int>(d.found.size()) < kMaxEffects) {
    RoundWinner winner;
    Diagnosis next = diagnose_round(request, fitting, holdout, effects, &winner);
    d.remaining = next.verdict;
    d.remaining_candidates = next.candidates;
    if (next.found.empty()) break;
    // the earlier effects as refitted together with this one
    for (std::size_t k = 0; k < effects.size(); ++k) {
      effects[k].values = winner.earlier_values[k];
      d.found[k].verdict.parameters = winner.earlier_parameters[k];
      if (k < winner.earlier_energy.size())
        for (const auto& [file, e] : winner.earlier_energy[k])
          if (!std::isnan(e)) d.found[k].energy_J[file] = e;
    }
    effects.push_back(*winner.effect);
    d.found.push_back(next.found.front());
    d.revised_edit = next.revised_edit;
    d.revised_where += "; " + next.revised_where;
    d.holdout_after = next.holdout_after;
    for (std::size_t r = 0; r < d.traces.size() && r < next.traces.size(); ++r) d.traces[r].after = next.traces[r].after;
  }
  if (!d.found.empty()) d.verdict.parameters = d.found.front().verdict.parameters;  // as refitted
  if (!d.found.empty()) replay_revised(request, d);
  for (const RecordingSet* set : {&fitting, &holdout})
    for (std::size_t k = 0; k < set->recordings().size(); ++k) d.defects.emplace_back(set->recordings()[k].file, set->defects(k));
  d.evaluations = fitting.evaluations() + holdout.evaluations();
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return d;
}

std::vector<const RecordingFigures*> recordings_by_effect_share(const Diagnosis& d) {
  std::vector<const RecordingFigures*> order;
  for (const RecordingFigures& r : d.recordings) order.push_back(&r);
  const auto share = [](const RecordingFigures* r) {
    const double base = r->before.simulated_energy_J.value_or(0.0);
    return r->effect_energy_J && base != 0.0 ? std::abs(*r->effect_energy_J / base) : 0.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](auto* a, auto* b) { return share(a) > share(b); });
  return order;
}

}  // namespace lever::diagnose
