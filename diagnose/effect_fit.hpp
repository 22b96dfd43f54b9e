// Fitting one candidate effect by re-simulation (docs/diagnose.md, "Fitting"): finite-difference
// sensitivities of the weighted residuals, a bounded linear least-squares step from the model as
// written (which also picks the subset of its parameters the data support), then Gauss-Newton
// with Levenberg damping until the cost settles.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "diagnose/candidates.hpp"
#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

struct FitSetup {
  const RecordingSet& recordings;
  const ChannelSigma& sigma;
  const std::vector<SimulatedRecording>& baseline_runs;  // the model as written
  const Residuals& baseline;
  std::function<void(const std::string&)> tick;  // after each evaluation
  bool split = false;  // a shaft as recorded: evidence over the channels an effect moves (delta_bic)
};

// The model's own parameters moved within their tolerance (mass, road load, capacity, ...), as
// linear columns at the model as written: what a candidate is judged against is the model so
// calibrated, so that a real but small parameter error is not named as a missing effect.
struct Calibration {
  std::vector<const std::vector<double>*> columns;
  std::vector<double> lo, hi;  // in steps
  // Free in the fit as well (a level the netlist declares it does not know), not only in judging
  // it. The 5 % parameter tolerance only judges: fitted together with a concealed 1.1 kW load on
  // the Volt, mass, road load and losses within it took 17 % of the load.
  std::vector<bool> fitted;
  // The residual after the best calibration of `r` (the weighted residual elements).
  std::vector<double> calibrated(const std::vector<double>& r) const;
  double cost(const std::vector<double>& r) const;  // the squared norm of calibrated(r): what a fit minimises
  Calibration fitted_part() const;                  // the columns free in the fit
};

struct EffectFit {
  std::vector<double> values;   // SI, every parameter (inactive ones at `none`)
  std::vector<double> sigma;    // 1-sigma, 0 for inactive ones
  std::vector<bool> active;
  Residuals residuals;
  std::vector<SimulatedRecording> runs;  // at `values` (the baseline runs for a sensor offset)
  Residuals calibrated;                  // `residuals` after the calibration (Calibration::calibrated)
  std::vector<double> start;             // the none values and thresholds it started from
  bool screened_out = false;
  bool solver_failed = false;            // the solver could not run the model with it, even pulled back             // the linear step promised too little to simulate it
};

// Sensitivities at the model as written (every parameter at its none value, thresholds at
// `at`): one column of d(residual)/d(parameter step) per parameter, one evaluation each
// (analytic for an offset). Threshold parameters get an empty column.
std::vector<std::vector<double>> sensitivities(const FitSetup& setup, const Candidate& candidate,
                                               const std::vector<double>& at);

// The residuals with the candidate at `values` (one evaluation, none for an offset); `runs`
// receives them. Empty when the solver cannot run the model with it.
std::optional<Residuals> evaluate(const FitSetup& setup, const Candidate& candidate, const std::vector<double>& values,
                                  std::vector<SimulatedRecording>* runs = nullptr);

// The subset of the free parameters with the lowest BIC, judged jointly with `calibration`
// against `calibrated_baseline` (thresholds held at `start`); the linear step from the model as
// written over that subset, refined by Gauss-Newton (`max_iterations`). `calibration` must leave
// out the candidate's own parameters. A candidate whose best linear step (with the calibration)
// lowers the calibrated squared residual by less than `screen_fraction` of it keeps that step
// (screened_out) without being simulated.
EffectFit fit_effect(const FitSetup& setup, const Candidate& candidate,
                     const std::vector<std::vector<double>>& columns, std::vector<double> start,
                     const Calibration& calibration, const Residuals& calibrated_baseline, double screen_fraction,
                     int max_iterations);

// The fit again from a start drawn with `seed` (each active parameter's excursion from `none`
// times U(0.5, 1.5)): the better of the two. Only for fits of two parameters or more, where a
// second local minimum is possible; a one-parameter fit is returned as it is.
EffectFit restart_fit(const FitSetup& setup, const Candidate& candidate, const EffectFit& fit,
                      const Calibration& calibration, unsigned seed, int max_iterations);

}  // namespace lever::diagnose
