#include "diagnose/channel_weights.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace lever::diagnose {

ChannelSigma channel_sigma(const std::vector<SimulatedRecording>& runs, const std::vector<Mismatch>& mismatches) {
  std::map<std::string, double> sum_sq, count, noise, lo, hi;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t s = 0; s < runs[r].measured.size(); ++s) {
      const std::string& name = runs[r].measured[s];
      const std::vector<double>& m = runs[r].recording.find(name)->values;
      if (!lo.count(name)) lo[name] = INFINITY, hi[name] = -INFINITY;
      for (std::size_t k = 0; k < m.size(); ++k) {
        if (std::isnan(m[k])) continue;
        const double e = m[k] - runs[r].simulated[s][k];
        sum_sq[name] += e * e;
        count[name] += 1;
        lo[name] = std::min(lo[name], m[k]);
        hi[name] = std::max(hi[name], m[k]);
      }
      const SignalMismatch& sm = mismatches[r].signals[s];
      noise[name] = std::max(noise[name], sm.noise * sm.scale);
    }
  ChannelSigma sigma;
  for (const auto& [name, n] : count) {
    if (n == 0) continue;
    const double range = hi[name] > lo[name] ? hi[name] - lo[name] : 1.0;
    sigma[name] = std::max({std::sqrt(sum_sq[name] / n), noise[name], 1e-3 * range});
  }
  return sigma;
}

std::vector<ChannelRange> offset_channels(const std::vector<SimulatedRecording>& runs, const std::vector<Mismatch>& mismatches) {
  std::vector<ChannelRange> out;
  for (const SimulatedRecording& run : runs)
    for (std::size_t s = 0; s < run.measured.size(); ++s) {
      const std::string& name = run.measured[s];
      bool starts = false;
      for (const std::string& st : run.started) {
        const std::string var = name.substr(name.find('.') + 1), inst = name.substr(0, name.find('.'));
        starts = starts || st.rfind(inst + "." + var + "_start", 0) == 0;
      }
      if (starts) continue;
      const std::vector<double>& m = run.recording.find(name)->values;
      double lo = INFINITY, hi = -INFINITY;
      for (double x : m)
        if (!std::isnan(x)) lo = std::min(lo, x), hi = std::max(hi, x);
      auto it = std::find_if(out.begin(), out.end(), [&](const ChannelRange& c) { return c.name == name; });
      if (it == out.end()) it = out.insert(out.end(), {name, 0.0, 0.0});
      it->range = std::max(it->range, hi - lo);
      const SignalMismatch& sm = mismatches[&run - runs.data()].signals[s];
      it->noise = std::max(it->noise, sm.noise * sm.scale);
    }
  return out;
}

bool mismatch_after_calibration(const std::vector<SimulatedRecording>& runs, const Residuals& calibrated,
                                const ChannelSigma& sigma) {
  std::size_t element = 0;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t s = 0; s < runs[r].measured.size(); ++s) {
      const std::string& name = runs[r].measured[s];
      const auto w = sigma.find(name);
      if (w == sigma.end()) continue;
      const std::vector<double>& m = runs[r].recording.find(name)->values;
      std::vector<double> model(m.size(), NAN);
      for (std::size_t k = 0; k < m.size(); ++k)
        if (!std::isnan(m[k])) model[k] = m[k] - calibrated.r[element++] * w->second;
      const SignalMismatch sm = locate_in_time(name, runs[r].recording.time, m, model);
      if (!sm.windows.empty()) return true;
    }
  return false;
}

}  // namespace lever::diagnose
