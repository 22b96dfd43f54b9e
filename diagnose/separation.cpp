#include "diagnose/separation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lever::diagnose {
namespace {

// RMS of (x - y) and of x over the samples where both are finite.
std::pair<double, double> rms_difference(const std::vector<double>& x, const std::vector<double>& y) {
  double dd = 0.0, xx = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k)
    if (std::isfinite(x[k]) && std::isfinite(y[k])) dd += (x[k] - y[k]) * (x[k] - y[k]), xx += x[k] * x[k], ++n;
  return n ? std::pair{std::sqrt(dd / n), std::sqrt(xx / n)} : std::pair{0.0, 0.0};
}

// A measured channel as the fit has it: a sensor offset reads the simulation through its offset.
std::vector<double> as_fitted(const FittedRuns& f, const SimulatedRecording& run, std::size_t s) {
  std::vector<double> y = run.simulated[s];
  if (run.measured[s] == f.offset_channel)
    for (double& v : y) v += f.offset;
  return y;
}

}  // namespace

Separation separate(const FittedRuns& a, const FittedRuns& b, const ChannelSigma& sigma) {
  Separation out;
  std::vector<std::string> measured;
  for (std::size_t r = 0; r < a.runs->size() && r < b.runs->size(); ++r) {
    const SimulatedRecording &ra = (*a.runs)[r], &rb = (*b.runs)[r];
    for (std::size_t s = 0; s < ra.measured.size() && s < rb.measured.size(); ++s) {
      measured.push_back(ra.measured[s]);
      const auto w = sigma.find(ra.measured[s]);
      if (w == sigma.end() || ra.measured[s] != rb.measured[s]) continue;
      const double d = rms_difference(as_fitted(a, ra, s), as_fitted(b, rb, s)).first / w->second;
      if (d > out.recorded_sigmas) out.recorded_sigmas = d, out.recording = ra.path, out.channel = ra.measured[s];
    }
    for (const auto& [name, values] : ra.context) {
      if (std::find(measured.begin(), measured.end(), name) != measured.end()) continue;
      const auto other = rb.context.find(name);
      if (other == rb.context.end()) continue;  // one effect's own instance: not a measurement of both
      const auto [d, size] = rms_difference(values, other->second);
      if (size > 0 && d / size > out.unrecorded_share) out.unrecorded_share = d / size, out.unrecorded = name;
    }
  }
  return out;
}

std::string separation_words(const std::string& winner, const std::string& other, const Separation& s) {
  char text[600];
  std::string out = winner + " and " + other +
                    " fit the recordings alike (delta BIC within 6): they move the recorded channels the same way";
  if (!s.channel.empty()) {
    std::snprintf(text, sizeof text, "; they differ most in %s on %s, by %.2g of its sigma RMS", s.channel.c_str(),
                  s.recording.c_str(), s.recorded_sigmas);
    out += text;
  }
  if (!s.unrecorded.empty() && s.unrecorded_share > 0.01) {
    std::snprintf(text, sizeof text, "; a recording of %s, which they move differently (by %.0f %% of its RMS), would separate them",
                  s.unrecorded.c_str(), 100.0 * s.unrecorded_share);
    out += text;
  } else {
    out += "; no signal of the model tells them apart: another cycle (other speeds and loads) might";
  }
  return out + ".";
}

}  // namespace lever::diagnose
