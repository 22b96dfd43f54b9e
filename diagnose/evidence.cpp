#include "diagnose/evidence.hpp"

#include <algorithm>
#include <cmath>

namespace lever::diagnose {
namespace {

constexpr double kCorrelationGone = 0.02;

}  // namespace

double effective_samples(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 8) return static_cast<double>(n);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  double c0 = 0.0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  if (!(c0 > 0)) return static_cast<double>(n);
  auto rho = [&](std::size_t lag) {
    double c = 0.0;
    for (std::size_t k = lag; k < n; ++k) c += (x[k] - mean) * (x[k - lag] - mean);
    return c / c0;
  };
  // Integrated autocorrelation time 1 + 2 sum_k rho_k, the sum by trapezoids over lags 1, 2, 4, ...
  // until the correlation has died out (below 0.02): white noise plus a slow misfit has a small
  // lag-1 correlation but a long tail, and the tail is what a fitted effect would be explaining.
  double previous_lag = 1.0, previous = rho(1), sum = std::max(previous, 0.0);
  for (std::size_t lag = 2; lag <= n / 4 && previous > kCorrelationGone; lag *= 2) {
    const double r = rho(lag);
    sum += 0.5 * (std::max(previous, 0.0) + std::max(r, 0.0)) * (static_cast<double>(lag) - previous_lag);
    previous_lag = static_cast<double>(lag), previous = r;
  }
  const double tau = 1.0 + 2.0 * sum;
  return std::clamp(static_cast<double>(n) / tau, 1.0, static_cast<double>(n));
}

std::vector<double> effective_samples_by_channel(const Residuals& residuals) {
  std::vector<double> n(residuals.channels.size(), 0.0);
  std::size_t k = 0;
  while (k < residuals.r.size()) {
    std::size_t end = k;
    while (end < residuals.r.size() && residuals.channel[end] == residuals.channel[k] &&
           residuals.recording[end] == residuals.recording[k])
      ++end;
    n[residuals.channel[k]] += effective_samples(std::vector<double>(residuals.r.begin() + k, residuals.r.begin() + end));
    k = end;
  }
  return n;
}

std::vector<std::string> moved_channels(const Residuals& before, const Residuals& after) {
  const std::vector<double> b = before.rss_by_channel(), a = after.rss_by_channel();
  const double whole = std::max(before.rss(), 1e-300);
  std::vector<std::string> moved;
  for (std::size_t c = 0; c < before.channels.size() && c < after.channels.size(); ++c)
    if (std::abs(a[c] - b[c]) > kMovedChannel * whole) moved.push_back(before.channels[c]);
  return moved;
}

Residuals only_channels(const Residuals& residuals, const std::vector<std::string>& channels) {
  Residuals out;
  std::vector<int> index(residuals.channels.size(), -1);
  for (std::size_t c = 0; c < residuals.channels.size(); ++c)
    if (std::find(channels.begin(), channels.end(), residuals.channels[c]) != channels.end())
      index[c] = static_cast<int>(out.channels.size()), out.channels.push_back(residuals.channels[c]);
  for (std::size_t k = 0; k < residuals.r.size(); ++k) {
    const int c = index[residuals.channel[k]];
    if (c < 0) continue;
    out.r.push_back(residuals.r[k]);
    out.channel.push_back(c);
    out.recording.push_back(residuals.recording[k]);
  }
  return out;
}

double delta_bic_by_channel(const Residuals& before, const Residuals& after, int extra_parameters) {
  const std::vector<double> n = effective_samples_by_channel(before), b = before.rss_by_channel(),
                            a = after.rss_by_channel();
  const double tiny = 1e-300;
  double sum = 0.0, samples = 0.0;
  for (std::size_t c = 0; c < before.channels.size(); ++c) {
    const auto at = std::find(after.channels.begin(), after.channels.end(), before.channels[c]);
    if (at == after.channels.end()) continue;
    sum += n[c] * std::log((a[std::size_t(at - after.channels.begin())] + tiny) / (b[c] + tiny));
    samples += n[c];
  }
  return sum + extra_parameters * std::log(std::max(1.0, samples));
}

double delta_bic(const Residuals& before, const Residuals& after, int extra_parameters, bool moved_only) {
  if (moved_only) {
    const std::vector<std::string> moved = moved_channels(before, after);
    if (!moved.empty())
      return delta_bic_by_channel(only_channels(before, moved), only_channels(after, moved), extra_parameters);
  }
  std::vector<double> n = effective_samples_by_channel(before);
  if (n.empty()) return 0.0;
  std::nth_element(n.begin(), n.begin() + n.size() / 2, n.end());
  const double samples = std::max(1.0, n[n.size() / 2] * static_cast<double>(n.size()));
  const double tiny = 1e-300;
  return samples * std::log((after.rss() + tiny) / (before.rss() + tiny)) + extra_parameters * std::log(samples);
}

}  // namespace lever::diagnose
