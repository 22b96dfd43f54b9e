#include "diagnose/energy_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "diagnose/signal_error.hpp"

namespace lever::diagnose {

std::vector<EnergyCheck> energy_checks(const std::vector<SimulatedRecording>& runs, const Residuals& residuals,
                                       const Residuals& calibrated, const ChannelSigma& sigma) {
  std::vector<EnergyCheck> out;
  std::size_t element = 0;
  for (const SimulatedRecording& run : runs) {
    EnergyCheck c;
    c.recording = run.path;
    // measured, simulated and calibrated pack voltage and current; calibrated residual per channel
    std::vector<double> mv, mi, sv, si, cv, ci;
    for (std::size_t s = 0; s < run.measured.size(); ++s) {
      const std::string& name = run.measured[s];
      const auto w = sigma.find(name);
      if (w == sigma.end()) continue;
      const std::vector<double>& m = run.recording.find(name)->values;
      std::vector<double> moved = run.simulated[s];
      for (std::size_t k = 0; k < m.size(); ++k) {
        if (std::isnan(m[k])) continue;
        // r = (m - sim) / sigma: the calibration's move of the residual is minus its move of sim
        moved[k] -= (calibrated.r[element] - residuals.r[element]) * w->second;
        ++element;
      }
      if (name == run.roles.battery_v()) mv = m, sv = run.simulated[s], cv = moved;
      if (name == run.roles.battery_i()) mi = m, si = run.simulated[s], ci = moved;
    }
    if (!mv.empty() && !mi.empty()) {
      std::vector<bool> present(mv.size());
      double v_sum = 0.0, i_sum = 0.0;
      int n = 0;
      for (std::size_t k = 0; k < mv.size(); ++k) {
        present[k] = !std::isnan(mv[k]) && !std::isnan(mi[k]);
        if (present[k]) v_sum += std::abs(mv[k]), i_sum += std::abs(mi[k]), ++n;
      }
      const double measured = energy(run.recording.time, mv, mi, present);
      const double simulated = energy(run.recording.time, sv, si, present);
      const double moved = energy(run.recording.time, cv, ci, present);
      if (simulated != 0.0) c.error_pct = 100.0 * (measured - simulated) / std::abs(simulated);
      if (moved != 0.0) c.calibrated_pct = 100.0 * (measured - moved) / std::abs(moved);
      // the energy figure's scatter from the measurement's own noise: white noise of sigma s
      // over n samples moves the integral of v*i by about s * (the other factor's mean) * duration /
      // sqrt(n). Its sigma from the first differences (1.4826 MAD / sqrt 2), which a slow model
      // error does not reach; a slow drift of the sensor is within the floor.
      const double duration = run.recording.time.back() - run.recording.time.front();
      const auto scatter = [&](const std::vector<double>& m, double other_mean) {
        std::vector<double> steps;
        for (std::size_t k = 1; k < m.size(); ++k)
          if (!std::isnan(m[k]) && !std::isnan(m[k - 1])) steps.push_back(std::abs(m[k] - m[k - 1]));
        if (steps.size() < 2) return 0.0;
        std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
        const double white = 1.4826 * steps[steps.size() / 2] / std::sqrt(2.0);
        return white * other_mean * duration / std::sqrt(double(steps.size()));
      };
      const double sv_J = scatter(mv, n ? i_sum / n : 0.0), si_J = scatter(mi, n ? v_sum / n : 0.0);
      const double noise_pct = moved != 0.0 ? 100.0 * std::hypot(sv_J, si_J) / std::abs(moved) : 0.0;
      c.allowed_pct = std::max(kEnergyFloorPct, kEnergySigmas * noise_pct);
    }
    out.push_back(c);
  }
  return out;
}

std::string energy_beyond_noise(const std::vector<EnergyCheck>& checks) {
  std::string out;
  for (const EnergyCheck& c : checks) {
    if (!c.beyond()) continue;
    char text[400];
    std::snprintf(text, sizeof text,
                  "%s%s's battery energy is off by %+.2f %% (%+.2f %% with the model's own parameters calibrated within "
                  "their tolerances), where its noise allows %.2f %%",
                  out.empty() ? "" : "; ", c.recording.c_str(), c.error_pct.value_or(NAN), *c.calibrated_pct, c.allowed_pct);
    out += text;
  }
  return out;
}

}  // namespace lever::diagnose
