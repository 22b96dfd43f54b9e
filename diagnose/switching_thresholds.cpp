#include "diagnose/switching_thresholds.hpp"

#include <algorithm>
#include <cmath>

namespace lever::diagnose {
namespace {

constexpr double kGrid = 0.25;         // [K]
constexpr double kWidestHysteresis = 8.0;  // [K]
constexpr double kPriorHysteresis = 2.0;  // [K] typical of a battery or cabin thermostat (1-3 K)
constexpr double kSmoothing = 10.0;        // [s] a pack's temperature moves by hundredths of a kelvin in it

struct Series {
  std::vector<double> power_residual, temperature;  // per sample, NaN where missing
};

const std::vector<double>* measured(const SimulatedRecording& run, const std::string& name) {
  const RecordingColumn* c = run.recording.find(name);
  return c ? &c->values : nullptr;
}

const std::vector<double>* simulated(const SimulatedRecording& run, const std::string& name) {
  for (std::size_t s = 0; s < run.measured.size(); ++s)
    if (run.measured[s] == name) return &run.simulated[s];
  const auto c = run.context.find(name);
  return c == run.context.end() ? nullptr : &c->second;
}

// A centred moving mean over `width` seconds (NaN samples skipped): a noisy temperature crosses a
// threshold early on a spike, the true one does not, and the hysteresis would then hold the error.
std::vector<double> smoothed(const std::vector<double>& time, const std::vector<double>& y, double width) {
  std::vector<double> out(y.size(), NAN);
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    while (hi < y.size() && time[hi] <= time[k] + width / 2) {
      if (!std::isnan(y[hi])) sum += y[hi], ++count;
      ++hi;
    }
    while (time[lo] < time[k] - width / 2) {
      if (!std::isnan(y[lo])) sum -= y[lo], --count;
      ++lo;
    }
    if (count > 0) out[k] = sum / count;
  }
  return out;
}

}  // namespace

std::vector<double> hysteresis(const std::vector<double>& temperature, double T_on, double T_off) {
  std::vector<double> on(temperature.size(), 0.0);
  double state = 0.0;
  for (std::size_t k = 0; k < temperature.size(); ++k) {
    const double T = temperature[k];
    if (T > T_on) state = 1.0;
    else if (T < T_off) state = 0.0;
    on[k] = state;
  }
  return on;
}

SwitchingFit switching_thresholds(const std::vector<SimulatedRecording>& runs, const std::string& instance) {
  SwitchingFit fit;
  std::vector<Series> series;
  double lo = INFINITY, hi = -INFINITY;
  for (const SimulatedRecording& run : runs) {
    const auto* v = measured(run, instance + ".v");
    const auto* i = measured(run, instance + ".i");
    const auto* vs = simulated(run, instance + ".v");
    const auto* is = simulated(run, instance + ".i");
    const auto* T = measured(run, instance + ".T");
    if (!T) T = simulated(run, instance + ".T");
    if (!v || !i || !vs || !is || !T) return fit;
    Series s;
    s.temperature = smoothed(run.recording.time, *T, kSmoothing);
    for (std::size_t k = 0; k < v->size(); ++k) s.power_residual.push_back((*v)[k] * (*i)[k] - (*vs)[k] * (*is)[k]);
    for (double t : s.temperature)
      if (!std::isnan(t)) lo = std::min(lo, t), hi = std::max(hi, t);
    series.push_back(std::move(s));
  }
  if (!(hi - lo > 2 * kGrid)) return fit;
  double best = INFINITY;
  for (double on = lo + kGrid; on < hi; on += kGrid)
    for (double off = on - kGrid; off > on - kWidestHysteresis && off > lo - kWidestHysteresis; off -= kGrid) {
      double sum_mr = 0.0, sum_m = 0.0, sum_rr = 0.0;
      for (const Series& s : series) {
        const std::vector<double> m = hysteresis(s.temperature, on, off);
        for (std::size_t k = 0; k < m.size(); ++k) {
          const double r = s.power_residual[k];
          if (std::isnan(r)) continue;
          sum_mr += m[k] * r;
          sum_m += m[k];
          sum_rr += r * r;
        }
      }
      if (sum_m <= 0) continue;
      const double P = std::max(0.0, sum_mr / sum_m);
      const double cost = sum_rr - 2 * P * sum_mr + P * P * sum_m;
      // A T_off the temperature never fell to gives the same switching as any lower one: among
      // such ties the prior's hysteresis decides (the fit reports it as unresolved).
      const bool tie = std::abs(cost - best) <= 1e-9 * std::abs(best) && fit.found && std::abs(on - fit.T_on) < 1e-9;
      if (tie && std::abs(on - off - kPriorHysteresis) < std::abs(fit.T_on - fit.T_off - kPriorHysteresis)) fit.T_off = off;
      if (cost < best && !tie) best = cost, fit = {true, on, off, P};
    }
  return fit;
}

}  // namespace lever::diagnose
