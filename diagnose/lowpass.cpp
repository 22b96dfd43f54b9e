#include "diagnose/lowpass.hpp"

#include <cmath>

namespace lever::diagnose {

namespace {

// One pass in the order `step` (+1 or -1) walks the samples.
void lowpass_pass(const std::vector<double>& time, std::vector<double>& y, double tau, int step) {
  const long n = static_cast<long>(y.size());
  bool started = false;
  double state = 0.0, last_time = 0.0;
  for (long k = step > 0 ? 0 : n - 1; k >= 0 && k < n; k += step) {
    if (std::isnan(y[k])) continue;
    if (started) state += (1.0 - std::exp(-std::abs(time[k] - last_time) / tau)) * (y[k] - state);
    else state = y[k];
    started = true;
    last_time = time[k];
    y[k] = state;
  }
}

}  // namespace

std::vector<double> zero_phase_lowpass(const std::vector<double>& time, const std::vector<double>& values, double tau) {
  std::vector<double> y = values;
  if (!(tau > 0.0)) return y;
  lowpass_pass(time, y, tau, +1);
  lowpass_pass(time, y, tau, -1);
  return y;
}

}  // namespace lever::diagnose
