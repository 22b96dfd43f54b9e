#include "diagnose/effect_fit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "core/error.hpp"

#include <Eigen/Dense>

#include "diagnose/box_least_squares.hpp"
#include "diagnose/evidence.hpp"

namespace lever::diagnose {
namespace {

// Where a cap with no sensitivity at its value as written is tried: these fractions of the way
// from that value to the farther bound of its range.
constexpr double kProbeFractions[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
constexpr int kGoldenSections = 8;  // one evaluation each; brackets the best probe to 1 % of the range

// Normalised coordinates: x = (value - none)/step.
struct Box {
  std::vector<double> lo, hi;
};

Box box_of(const Candidate& c) {
  Box b;
  for (const FreeParameter& p : c.parameters) {
    b.lo.push_back((p.lower - p.none) / p.step);
    b.hi.push_back((p.upper - p.none) / p.step);
  }
  return b;
}

Residuals shifted(const Residuals& base, const std::vector<double>& r) {
  Residuals out = base;
  out.r = r;
  return out;
}

std::vector<double> to_values(const Candidate& c, const std::vector<double>& start, const std::vector<int>& subset,
                              const std::vector<double>& x) {
  std::vector<double> v = start;
  for (std::size_t a = 0; a < subset.size(); ++a) {
    const FreeParameter& p = c.parameters[subset[a]];
    v[subset[a]] = std::clamp(p.none + x[a] * p.step, p.lower, p.upper);
  }
  return v;
}

// The fit's uncertainty: Gauss-Newton covariance, the residual variance per effective sample, at
// the residual `at` after the fitted calibration (`free`). Its columns join the effect's in the
// design matrix and the effect's block of the inverse is kept: the marginal uncertainty, with a
// declared level or scale as free as in the fit (a load's SOC and a capacity's trade off).
std::vector<double> uncertainty(const Candidate& c, const std::vector<int>& subset,
                                const std::vector<std::vector<double>>& cols, const Residuals& at,
                                const Calibration& free) {
  std::vector<double> sigma(c.parameters.size(), 0.0);
  const int k = static_cast<int>(subset.size()), m = static_cast<int>(free.columns.size());
  const std::size_t n = at.r.size();
  if (k == 0 || n <= static_cast<std::size_t>(k + m)) return sigma;
  Eigen::MatrixXd J(n, k + m);
  const auto column = [n](const std::vector<double>& col) {
    return Eigen::Map<const Eigen::VectorXd>(col.data(), static_cast<Eigen::Index>(n));
  };
  for (int j = 0; j < k; ++j) J.col(j) = column(cols[j]);
  for (int j = 0; j < m; ++j) J.col(k + j) = column(*free.columns[j]);
  const Residuals calibrated = shifted(at, free.calibrated(at.r));
  double n_eff = 0.0;
  for (double e : effective_samples_by_channel(calibrated)) n_eff += e;
  const double inflation = static_cast<double>(n) / std::max(n_eff, 1.0);
  const double s2 = calibrated.rss() / static_cast<double>(n - k - m) * inflation;
  const Eigen::MatrixXd cov = (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse() * s2;
  for (int j = 0; j < k; ++j) {
    // a parameter the data do not move at all is unresolved, not exact
    const bool resolved = J.col(j).squaredNorm() > 0;
    sigma[subset[j]] = resolved ? std::sqrt(std::max(cov(j, j), 0.0)) * c.parameters[subset[j]].step : NAN;
  }
  return sigma;
}

// The residual `r` at the effect's step `x` after the best joint move of the effect's own
// parameters (linearised by `own`, inside lo..hi) and of the calibration: how the candidate is
// judged against the calibrated model, whatever the effect alone absorbed of a parameter error.
std::vector<double> jointly_calibrated(const std::vector<double>& r, const std::vector<const std::vector<double>*>& own,
                                       const std::vector<double>& lo, const std::vector<double>& hi,
                                       const std::vector<double>& x, const Calibration& calibration) {
  std::vector<const std::vector<double>*> cols = calibration.columns;
  std::vector<double> l = calibration.lo, h = calibration.hi;
  for (std::size_t a = 0; a < own.size(); ++a) cols.push_back(own[a]), l.push_back(lo[a] - x[a]), h.push_back(hi[a] - x[a]);
  if (cols.empty()) return r;
  return apply_step(r, cols, box_least_squares(r, cols, l, h).x);
}

}  // namespace

std::optional<Residuals> evaluate(const FitSetup& setup, const Candidate& candidate, const std::vector<double>& values,
                                  std::vector<SimulatedRecording>* runs) {
  if (!candidate.edit) {
    if (runs) *runs = setup.baseline_runs;
    return weighted_residuals(setup.baseline_runs, setup.sigma, candidate.channel, values[0]);
  }
  std::vector<SimulatedRecording> simulated;
  try {
    simulated = setup.recordings.simulate(candidate.edit(values));
  } catch (const SolverError&) {
    // an effect this large takes the model where it cannot run (a pack that cannot carry the
    // current): that point is no fit, and the search steps back from it
    if (setup.tick) setup.tick(candidate.effect + " " + candidate.where + " (solver failed)");
    return std::nullopt;
  }
  if (setup.tick) setup.tick(candidate.effect + " " + candidate.where);
  Residuals r = weighted_residuals(simulated, setup.sigma);
  if (runs) *runs = std::move(simulated);
  return r;
}

namespace {

// d(residual)/d(step) of parameter j at `values` (whose residual is `at`): forward, or backward at
// the upper bound or when the forward point fails; empty when neither runs.
std::vector<double> difference_column(const FitSetup& setup, const Candidate& candidate, std::vector<double> values,
                                      std::size_t j, const Residuals& at) {
  const FreeParameter& p = candidate.parameters[j];
  const double base = values[j];
  for (double h : {p.step, -p.step}) {
    if (base + h > p.upper || base + h < p.lower) continue;
    values[j] = base + h;
    const std::optional<Residuals> r = evaluate(setup, candidate, values);
    if (!r) continue;
    std::vector<double> column(r->r.size());
    for (std::size_t k = 0; k < column.size(); ++k) column[k] = (r->r[k] - at.r[k]) * (p.step / h);
    return column;
  }
  return {};
}

}  // namespace

std::vector<std::vector<double>> sensitivities(const FitSetup& setup, const Candidate& candidate,
                                               const std::vector<double>& at) {
  std::vector<std::vector<double>> columns(candidate.parameters.size());
  for (std::size_t j = 0; j < candidate.parameters.size(); ++j) {
    if (candidate.switching_thresholds && j > 0) continue;
    std::vector<double> v = at;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!(candidate.switching_thresholds && i > 0)) v[i] = candidate.parameters[i].none;
    columns[j] = difference_column(setup, candidate, v, j, setup.baseline);
  }
  return columns;
}

std::vector<double> Calibration::calibrated(const std::vector<double>& r) const {
  if (columns.empty()) return r;
  return apply_step(r, columns, box_least_squares(r, columns, lo, hi).x);
}

double Calibration::cost(const std::vector<double>& r) const {
  double sum = 0.0;
  for (double x : calibrated(r)) sum += x * x;
  return sum;
}

Calibration Calibration::fitted_part() const {
  Calibration part;
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (k < fitted.size() && fitted[k]) part.columns.push_back(columns[k]), part.lo.push_back(lo[k]), part.hi.push_back(hi[k]);
  return part;
}

namespace {

struct Subset {
  std::vector<int> parameters;
  double cost = INFINITY;  // of its linear step with the calibration
};

// The subset with the lowest BIC of its linear step taken together with the calibration.
Subset choose_subset(const FitSetup& setup, const Candidate& candidate, const std::vector<std::vector<double>>& columns,
                     const Box& box, const Calibration& calibration, const Residuals& calibrated_baseline) {
  std::vector<int> fittable;
  for (std::size_t j = 0; j < candidate.parameters.size(); ++j)
    if (!columns[j].empty()) fittable.push_back(static_cast<int>(j));
  Subset best;
  double best_bic = INFINITY;
  const int m = static_cast<int>(fittable.size());
  for (int mask = 1; mask < (1 << m); ++mask) {
    std::vector<int> s;
    for (int a = 0; a < m; ++a)
      if (mask & (1 << a)) s.push_back(fittable[a]);
    if (candidate.first_required && s.front() != 0) continue;
    std::vector<const std::vector<double>*> cols = calibration.columns;
    std::vector<double> lo = calibration.lo, hi = calibration.hi;
    for (int j : s) cols.push_back(&columns[j]), lo.push_back(box.lo[j]), hi.push_back(box.hi[j]);
    const BoxSolution joint = box_least_squares(setup.baseline.r, cols, lo, hi);
    const double bic = delta_bic(calibrated_baseline, shifted(setup.baseline, apply_step(setup.baseline.r, cols, joint.x)),
                                 static_cast<int>(s.size()), setup.split);
    if (bic < best_bic) best_bic = bic, best = {s, joint.cost};
  }
  return best;
}

// The refinement's state: the active parameters, their normalised values and sensitivities.
struct Refinement {
  std::vector<int> subset;
  std::vector<double> x;
  std::vector<std::vector<double>> cols;
  std::vector<double> lo, hi;  // the box, absolute
};

// Gauss-Newton with step halving from `r.x` (already evaluated into `fit`), while the cost falls
// and the linear model has not landed; `predicted` is what the last linear step promised. The
// cost is the residual after the best `free` calibration (Calibration::fitted_part): each step
// moves the effect together with the levels the model does not know (linear columns at the
// model as written), so that the effect is not bent to make up for where they sit.
void refine(const FitSetup& setup, const Candidate& candidate, const std::vector<double>& start,
            const Calibration& calibration, Refinement& r, EffectFit& fit, double predicted, double drop, bool force_first,
            int max_iterations) {
  double cost = calibration.cost(fit.residuals.r);
  for (int it = 0; it < max_iterations; ++it) {
    if (!(force_first && it == 0) && std::abs(cost - predicted) <= (it > 0 ? 0.02 : 0.005) * std::max(drop, 1e-300)) break;
    // sensitivities at the present point, by forward differences
    bool columns = true;
    for (std::size_t a = 0; a < r.subset.size() && columns; ++a) {
      std::vector<double> column = difference_column(setup, candidate, fit.values, r.subset[a], fit.residuals);
      columns = !column.empty();
      if (columns) r.cols[a] = std::move(column);
    }
    if (!columns) break;
    std::vector<const std::vector<double>*> pointers;
    std::vector<double> lo, hi;
    for (std::size_t a = 0; a < r.subset.size(); ++a)
      pointers.push_back(&r.cols[a]), lo.push_back(r.lo[a] - r.x[a]), hi.push_back(r.hi[a] - r.x[a]);
    pointers.insert(pointers.end(), calibration.columns.begin(), calibration.columns.end());
    lo.insert(lo.end(), calibration.lo.begin(), calibration.lo.end());
    hi.insert(hi.end(), calibration.hi.begin(), calibration.hi.end());
    const BoxSolution ls = box_least_squares(fit.residuals.r, pointers, lo, hi);
    bool improved = false;
    for (double damping : {1.0, 0.5, 0.25}) {
      std::vector<double> trial = r.x;
      for (std::size_t a = 0; a < trial.size(); ++a) trial[a] += damping * ls.x[a];
      std::vector<SimulatedRecording> runs;
      const std::vector<double> values = to_values(candidate, start, r.subset, trial);
      std::optional<Residuals> e = evaluate(setup, candidate, values, &runs);
      const double trial_cost = e ? calibration.cost(e->r) : INFINITY;
      if (trial_cost < cost) {
        improved = cost - trial_cost > 1e-4 * trial_cost;
        predicted = ls.cost;
        r.x = trial;
        fit.values = values;
        fit.residuals = std::move(*e);
        fit.runs = std::move(runs);
        cost = trial_cost;
        break;
      }
    }
    if (!improved) break;
  }
}

void finish(const Candidate& candidate, const Refinement& r, const Calibration& calibration, EffectFit& fit) {
  std::vector<const std::vector<double>*> pointers;
  for (const auto& c : r.cols) pointers.push_back(&c);
  fit.sigma = uncertainty(candidate, r.subset, r.cols, fit.residuals, calibration.fitted_part());
  fit.calibrated = shifted(fit.residuals, jointly_calibrated(fit.residuals.r, pointers, r.lo, r.hi, r.x, calibration));
}

// Caps that bind nowhere at their values as written (a regeneration limit above every braking
// the model asks for) have no sensitivity there, and the linear step cannot leave them. They are
// probed instead along their ranges and bracketed by golden sections, the best first, while a
// cap lowers the residual by more than the screen. Earlier effects take their linear step at
// every probe; with them, or with a second cap, the moved parameters then settle together by
// Gauss-Newton.
std::optional<EffectFit> fit_from_probes(const FitSetup& setup, const Candidate& candidate,
                                         const std::vector<std::vector<double>>& columns, const Calibration& calibration,
                                         double screen_fraction, int max_iterations) {
  const auto moves = [&](const std::vector<double>& column) {
    double sum = 0.0;
    for (double x : column) sum += x * x;
    return sum > 1e-9 * setup.baseline.rss();
  };
  // the caps that bind nowhere, probed; the parameters that move the residual take their linear
  // step at each probe: a cap that binds already (a torque cap the model reaches), and in a later
  // round the earlier effects' parameters, from their fitted values (their `none`). A binding
  // torque cap once sent the whole fit to the usual linear step, where the power cap beside it,
  // with no sensitivity, never moved: a concealed 20 kW power cap came back `unexplained`.
  std::vector<int> caps, others;
  for (std::size_t j = 0; j < candidate.parameters.size(); ++j) {
    const bool live = !columns[j].empty() && moves(columns[j]);
    if (candidate.parameters[j].cap && !live) caps.push_back(static_cast<int>(j));
    else if (live) others.push_back(static_cast<int>(j));
  }
  if (caps.empty()) return std::nullopt;
  const Box box = box_of(candidate);
  std::vector<double> start;
  for (const FreeParameter& q : candidate.parameters) start.push_back(q.none);
  std::vector<const std::vector<double>*> other_columns;
  std::vector<double> other_lo, other_hi;
  for (int j : others) other_columns.push_back(&columns[j]), other_lo.push_back(box.lo[j]), other_hi.push_back(box.hi[j]);
  const double screen = screen_fraction * setup.baseline.rss();
  std::vector<double> best_values = start;
  double best_cost = setup.baseline.rss();
  // A cap at `fraction` of the way from its value as written to the farther bound of its range,
  // the rest at `from`, with the others' linear step on its residual (an earlier heater gives back
  // what a cap now explains): the cost of that step and all the values.
  const auto probe = [&](int cap, const std::vector<double>& from, double fraction, std::vector<double>* values) -> double {
    const FreeParameter& p = candidate.parameters[cap];
    const double far = std::abs(p.upper - p.none) > std::abs(p.lower - p.none) ? p.upper : p.lower;
    *values = from;
    (*values)[cap] = p.none + fraction * (far - p.none);
    std::optional<Residuals> e = evaluate(setup, candidate, *values, nullptr);
    if (!e) return INFINITY;
    if (others.empty()) return e->rss();
    const BoxSolution ls = box_least_squares(e->r, other_columns, other_lo, other_hi);
    for (std::size_t a = 0; a < others.size(); ++a) {
      const FreeParameter& q = candidate.parameters[others[a]];
      (*values)[others[a]] = std::clamp(q.none + ls.x[a] * q.step, q.lower, q.upper);
    }
    return ls.cost;
  };
  struct Probed {
    int cap = -1;
    double fraction = 0.0, cost = INFINITY;
    std::vector<double> values;  // empty: no probe beat the ceiling
  };
  // Best first: every cap still as written is probed along its range from where the others were
  // left, and the one whose best probe lowers the residual most (by more than the screen) moves,
  // bracketed by golden sections between that probe's neighbours (a cap's residual has a kink
  // where it starts to bind, which differences across it would misjudge). A torque cap moved
  // first regardless would stand in for a power cap, and the power cap could not take it back.
  // Beside a cap that binds already, a cap that binds nowhere is first probed at three points
  // only; the full probing follows only where one of them lowers the residual by more than the
  // screen. Probed in full on every case, it doubled a null case's time and moved nothing.
  const bool beside_binding = std::any_of(others.begin(), others.end(), [&](int j) { return candidate.parameters[j].cap; });
  if (beside_binding) {
    // the reference is the binding cap's own linear step with the unbound one as written: a probe
    // must add to what that step already explains
    best_cost = box_least_squares(setup.baseline.r, other_columns, other_lo, other_hi).cost;
    bool promising = false;
    std::vector<double> values;
    for (int cap : caps)
      for (double fraction : {0.3, 0.6, 0.9})
        promising = promising || probe(cap, best_values, fraction, &values) < best_cost - screen;
    if (!promising) return std::nullopt;
  }
  std::vector<int> moved;
  while (moved.size() < caps.size()) {
    Probed best{-1, 0.0, best_cost - screen, {}};
    std::vector<double> values;
    for (int cap : caps) {
      if (std::find(moved.begin(), moved.end(), cap) != moved.end()) continue;
      for (double fraction : kProbeFractions)
        if (const double cost = probe(cap, best_values, fraction, &values); cost < best.cost) best = {cap, fraction, cost, values};
    }
    if (best.values.empty()) break;
    // Golden sections keep one inner point from the step before: one evaluation per section.
    const std::vector<double> from = best_values;
    const double spacing = kProbeFractions[1] - kProbeFractions[0];
    double lo = std::max(0.0, best.fraction - spacing), hi = std::min(1.0, best.fraction + spacing);
    constexpr double kGolden = 0.6180339887498949;
    std::vector<double> left_values, right_values;
    double left = hi - kGolden * (hi - lo), right = lo + kGolden * (hi - lo);
    double left_cost = probe(best.cap, from, left, &left_values), right_cost = probe(best.cap, from, right, &right_values);
    for (int it = 0; it < kGoldenSections; ++it) {
      if (left_cost < right_cost) {
        hi = right, right = left, right_cost = left_cost, right_values = left_values;
        left = hi - kGolden * (hi - lo), left_cost = probe(best.cap, from, left, &left_values);
      } else {
        lo = left, left = right, left_cost = right_cost, left_values = right_values;
        right = lo + kGolden * (hi - lo), right_cost = probe(best.cap, from, right, &right_values);
      }
    }
    for (const auto& [cost, at] : {std::pair{left_cost, &left_values}, std::pair{right_cost, &right_values}})
      if (cost < best.cost) best.cost = cost, best.values = *at;
    best_cost = best.cost, best_values = std::move(best.values);
    moved.push_back(best.cap);
  }
  if (moved.empty()) return std::nullopt;
  EffectFit best;
  std::optional<Residuals> e = evaluate(setup, candidate, best_values, &best.runs);
  if (!e) return std::nullopt;
  best.values = best_values, best.residuals = std::move(*e), best.start = start;
  best.active.assign(candidate.parameters.size(), false);
  Refinement r;
  std::vector<int> subset = moved;
  subset.insert(subset.end(), others.begin(), others.end());
  for (int j : subset) {
    best.active[j] = true;
    r.subset.push_back(j);
    r.x.push_back((best.values[j] - candidate.parameters[j].none) / candidate.parameters[j].step);
    r.cols.push_back(difference_column(setup, candidate, best.values, j, best.residuals));
    if (r.cols.back().empty()) r.cols.back().assign(best.residuals.r.size(), 0.0);  // the solver failed: unresolved
    r.lo.push_back(box.lo[j]), r.hi.push_back(box.hi[j]);
  }
  // a cap alone stays where the sections left it; with the earlier effects or a second cap,
  // all of them settle together
  if (subset.size() > 1)
    refine(setup, candidate, start, calibration.fitted_part(), r, best, -INFINITY, 1.0, true, max_iterations);
  finish(candidate, r, calibration, best);
  return best;
}

}  // namespace

EffectFit fit_effect(const FitSetup& setup, const Candidate& candidate, const std::vector<std::vector<double>>& columns,
                     std::vector<double> start, const Calibration& calibration, const Residuals& calibrated_baseline,
                     double screen_fraction, int max_iterations) {
  if (std::any_of(candidate.parameters.begin(), candidate.parameters.end(), [](const FreeParameter& p) { return p.cap; }))
    if (std::optional<EffectFit> probed = fit_from_probes(setup, candidate, columns, calibration, screen_fraction, max_iterations))
      return *probed;
  const Box box = box_of(candidate);
  for (std::size_t j = 0; j < start.size(); ++j)
    if (!(candidate.switching_thresholds && j > 0)) start[j] = candidate.parameters[j].none;
  const Subset chosen = choose_subset(setup, candidate, columns, box, calibration, calibrated_baseline);

  EffectFit fit;
  fit.active.assign(candidate.parameters.size(), false);
  for (int j : chosen.parameters) fit.active[j] = true;
  fit.start = start;
  // The effect from the model as written, with the levels it does not know free: what the revised
  // netlist will hold (those levels stay what the model as written is trusted to).
  const Calibration free = calibration.fitted_part();
  Refinement r;
  r.subset = chosen.parameters;
  for (int j : r.subset) r.cols.push_back(columns[j]), r.lo.push_back(box.lo[j]), r.hi.push_back(box.hi[j]);
  std::vector<const std::vector<double>*> pointers;
  for (const auto& c : r.cols) pointers.push_back(&c);
  BoxSolution step{{}, free.cost(setup.baseline.r)};
  if (!r.subset.empty()) {
    std::vector<const std::vector<double>*> joint = pointers;
    std::vector<double> lo = r.lo, hi = r.hi;
    joint.insert(joint.end(), free.columns.begin(), free.columns.end());
    lo.insert(lo.end(), free.lo.begin(), free.lo.end());
    hi.insert(hi.end(), free.hi.begin(), free.hi.end());
    step = box_least_squares(setup.baseline.r, joint, lo, hi);
    step.x.resize(r.subset.size());
  }
  r.x = step.x;
  fit.values = to_values(candidate, start, r.subset, r.x);
  // Screened on the squared residual, not the BIC: the differenced columns carry the solver's
  // scatter into channels the effect does not touch, which the per-channel BIC magnifies.
  fit.screened_out = !(calibrated_baseline.rss() - chosen.cost > screen_fraction * calibrated_baseline.rss());
  if (r.subset.empty() || fit.screened_out) {
    // no evidence even to first order: the linear step is the answer, not worth a simulation
    fit.sigma.assign(start.size(), 0.0);
    fit.residuals = shifted(setup.baseline, apply_step(setup.baseline.r, pointers, r.x));
    fit.calibrated = shifted(fit.residuals, jointly_calibrated(fit.residuals.r, pointers, r.lo, r.hi, r.x, calibration));
    fit.runs = setup.baseline_runs;
    return fit;
  }
  // Switching thresholds join the refinement once the load is on: the simulated switching
  // instant moves smoothly with them (a state event), so differences then see them.
  const bool thresholds = candidate.switching_thresholds && fit.active[0];
  if (thresholds)
    for (int j : {1, 2}) {
      r.subset.push_back(j);
      r.cols.emplace_back(setup.baseline.r.size(), 0.0);
      r.x.push_back((start[j] - candidate.parameters[j].none) / candidate.parameters[j].step);
      r.lo.push_back(box.lo[j]), r.hi.push_back(box.hi[j]);
      fit.active[j] = true;
    }
  // the linear step, pulled back towards the model as written while the solver cannot run it
  std::optional<Residuals> first;
  for (int pull = 0; pull < 4 && !first; ++pull) {
    if (pull > 0)
      for (std::size_t a = 0; a < r.x.size(); ++a)
        if (!(thresholds && a + 2 >= r.x.size())) r.x[a] *= 0.5;
    fit.values = to_values(candidate, start, r.subset, r.x);
    first = evaluate(setup, candidate, fit.values, &fit.runs);
  }
  if (!first) {
    fit.solver_failed = true;
    fit.sigma.assign(start.size(), 0.0);
    fit.residuals = setup.baseline;
    fit.calibrated = calibrated_baseline;
    fit.runs = setup.baseline_runs;
    return fit;
  }
  fit.residuals = std::move(*first);
  refine(setup, candidate, start, free, r, fit, step.cost, free.cost(setup.baseline.r) - step.cost, thresholds,
         max_iterations);
  finish(candidate, r, calibration, fit);
  return fit;
}

EffectFit restart_fit(const FitSetup& setup, const Candidate& candidate, const EffectFit& fit,
                      const Calibration& calibration, unsigned seed, int max_iterations) {
  std::vector<int> subset;
  for (std::size_t j = 0; j < fit.active.size(); ++j)
    if (fit.active[j]) subset.push_back(static_cast<int>(j));
  if (subset.size() < 2 || fit.screened_out) return fit;
  const Box box = box_of(candidate);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> factor(0.5, 1.5);
  Refinement r;
  r.subset = subset;
  EffectFit again = fit;
  for (int j : subset) {
    const FreeParameter& p = candidate.parameters[j];
    // a start elsewhere along each parameter's excursion from `none`, inside the box
    const double x = (fit.values[j] - p.none) / p.step * factor(random);
    r.x.push_back(std::clamp(x, box.lo[j], box.hi[j]));
    r.cols.emplace_back(fit.residuals.r.size(), 0.0);
    r.lo.push_back(box.lo[j]), r.hi.push_back(box.hi[j]);
  }
  again.values = to_values(candidate, fit.start, r.subset, r.x);
  std::optional<Residuals> first = evaluate(setup, candidate, again.values, &again.runs);
  if (!first) return fit;
  again.residuals = std::move(*first);
  const Calibration free = calibration.fitted_part();
  refine(setup, candidate, fit.start, free, r, again, -INFINITY, 1.0, true, max_iterations);
  if (!(free.cost(again.residuals.r) < free.cost(fit.residuals.r))) return fit;
  finish(candidate, r, calibration, again);
  return again;
}

}  // namespace lever::diagnose
