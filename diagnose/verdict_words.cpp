#include "diagnose/verdict_words.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lever::diagnose {
namespace {

std::string figure(const char* pattern, double v) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}

std::string where(const CandidateResult& c) { return c.effect + " (" + (c.channel.empty() ? c.component : c.channel) + ")"; }

}  // namespace

std::string parameter_words(const FittedParameter& p, const std::string& plus_minus) {
  const std::string unit = p.unit.empty() ? "" : " " + p.unit;
  const std::string value = p.name + " = " + figure("%.4g", p.value);
  if (!p.fitted) return value + unit + " (not fitted)";
  if (!std::isfinite(p.sigma) || !(p.sigma > 0)) return value + unit + " (uncertainty unresolved)";
  return value + " " + plus_minus + " " + figure("%.2g", p.sigma) + unit;
}

std::string residual_change_words(double gain_pct) {
  if (!std::isfinite(gain_pct)) return "cannot be compared";
  if (gain_pct >= 0) return "falls by " + figure("%.1f", gain_pct) + " %";
  if (gain_pct >= -100) return "grows by " + figure("%.1f", -gain_pct) + " %";
  return "grows " + figure("%.3g", 1.0 - gain_pct / 100.0) + "-fold";
}

std::string gain_cell(double gain_pct) {
  if (!std::isfinite(gain_pct)) return "n/a";
  if (gain_pct >= -100) return figure("%.3g", gain_pct);
  return "x" + figure("%.3g", 1.0 - gain_pct / 100.0);
}

std::string why_it_won(const std::vector<CandidateResult>& ranked) {
  if (ranked.empty() || !ranked.front().passed) return "";
  const CandidateResult& w = ranked.front();
  std::vector<std::string> seen{w.effect};
  std::string out;
  for (std::size_t k = 1; k < ranked.size() && seen.size() < 3; ++k) {
    const CandidateResult& c = ranked[k];
    if (std::find(seen.begin(), seen.end(), c.effect) != seen.end()) continue;
    seen.push_back(c.effect);
    std::string line = where(c);
    if (!c.passed)
      line += " failed: " + c.reason;
    else
      line += " passed too, with delta BIC " + figure("%.1f", c.delta_bic_calibrated) + " against the winner's " +
              figure("%.1f", w.delta_bic_calibrated) + "; held out its residual " + residual_change_words(c.holdout_gain_pct) +
              " against the winner's " + residual_change_words(w.holdout_gain_pct);
    out += (out.empty() ? "" : "; ") + line;
  }
  return out.empty() ? "" : where(w) + " over " + out + ".";
}

}  // namespace lever::diagnose
