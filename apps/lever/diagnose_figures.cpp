#include "apps/lever/diagnose_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "apps/lever/plot_axis.hpp"

namespace lever::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A difference of two values shifts by no offset: only the scale applies.
std::vector<double> shown(const std::vector<double>& si, const DisplayUnit& unit, bool difference = false) {
  std::vector<double> out(si.size());
  for (std::size_t k = 0; k < si.size(); ++k) out[k] = (si[k] - (difference ? 0 : unit.offset)) / unit.scale;
  return out;
}

const std::vector<double>& column(const std::vector<std::vector<double>>& columns, std::size_t k) {
  static const std::vector<double> none;
  return k < columns.size() ? columns[k] : none;
}

// measured - before; NaN where either is missing (or absent).
std::vector<double> residual(const diagnose::RecordingTraces& trace, std::size_t k) {
  const std::vector<double>& m = column(trace.measured, k);
  const std::vector<double>& b = column(trace.before, k);
  std::vector<double> r(trace.time.size(), kNaN);
  for (std::size_t i = 0; i < r.size() && i < m.size() && i < b.size(); ++i) r[i] = m[i] - b[i];
  return r;
}

// The cell of v among increasing edges, or npos outside them.
std::size_t cell_of(const std::vector<double>& edges, double v) {
  if (!std::isfinite(v) || edges.size() < 2 || v < edges.front() || v > edges.back()) return std::string::npos;
  const auto it = std::upper_bound(edges.begin(), edges.end(), v);
  return std::min<std::size_t>(it - edges.begin(), edges.size() - 1) - 1;
}

}  // namespace

DisplayUnit display_unit(const std::string& signal) {
  const std::size_t dot = signal.rfind('.');
  const std::string owner = dot == std::string::npos ? "" : signal.substr(0, dot);
  const std::string var = dot == std::string::npos ? signal : signal.substr(dot + 1);
  const std::string last_owner = owner.substr(owner.rfind('.') == std::string::npos ? 0 : owner.rfind('.') + 1);
  if (var == "v" && last_owner == "body") return {"km/h", 1 / 3.6, 0};
  if (var == "T") return {"C", 1, 273.15};
  if (var == "SOC" || var == "soc") return {"", 1, 0};
  if (var == "v") return {"V", 1, 0};
  if (var == "i") return {"A", 1, 0};
  if (var == "P") return {"W", 1, 0};
  if (var == "w") return {"rad/s", 1, 0};
  if (var == "tau") return {"N*m", 1, 0};
  return {"SI", 1, 0};
}

std::vector<LineFigure> residual_figures(const diagnose::RecordingTraces& trace) {
  std::vector<LineFigure> out;
  for (std::size_t k = 0; k < trace.signals.size(); ++k) {
    const DisplayUnit unit = display_unit(trace.signals[k]);
    LineFigure f;
    f.title = trace.file + ": " + trace.signals[k] + ", measured - simulated";
    f.y_label = "residual";
    f.y_unit = unit.label;
    f.group = trace.file;  // one recording's panels zoom together
    f.left.push_back({trace.signals[k] + " residual", trace.time, shown(residual(trace, k), unit, true)});
    f.bands = trace.windows;
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<LineFigure> holdout_figures(const diagnose::RecordingTraces& trace) {
  std::vector<LineFigure> out;
  for (std::size_t k = 0; k < trace.signals.size(); ++k) {
    const DisplayUnit unit = display_unit(trace.signals[k]);
    LineFigure f;
    f.title = trace.file + ": " + trace.signals[k];
    f.y_label = trace.signals[k];
    f.y_unit = unit.label;
    f.group = trace.file;
    f.left.push_back({"measured", trace.time, shown(column(trace.measured, k), unit), true});
    f.left.push_back({"model as written", trace.time, shown(column(trace.before, k), unit)});
    if (!column(trace.after, k).empty())
      f.left.push_back({"revised model", trace.time, shown(column(trace.after, k), unit)});
    out.push_back(std::move(f));
  }
  return out;
}

HeatFigure region_figure(const std::vector<diagnose::RecordingTraces>& traces, const std::string& signal) {
  struct Sample {
    double speed, power, r;
  };
  std::vector<Sample> samples;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const diagnose::RecordingTraces& t : traces) {
    const auto at = std::find(t.signals.begin(), t.signals.end(), signal);
    if (t.held_out || at == t.signals.end()) continue;
    const std::size_t k = at - t.signals.begin();
    for (double m : column(t.measured, k))
      if (std::isfinite(m)) lo = std::min(lo, m), hi = std::max(hi, m);
    const std::vector<double> r = residual(t, k);
    for (std::size_t i = 0; i < r.size() && i < t.speed.size() && i < t.power.size(); ++i)
      if (std::isfinite(r[i]) && std::isfinite(t.speed[i]) && std::isfinite(t.power[i]))
        samples.push_back({t.speed[i] * 3.6, t.power[i] / 1000, r[i]});
  }
  HeatFigure f;
  f.title = signal + ": mean residual over the operating region";
  f.x_label = "vehicle speed [km/h]";
  f.y_label = "battery power [kW] (> 0 discharging)";
  f.value_label = "% of range";
  std::vector<double> speeds, powers;
  for (const Sample& s : samples) speeds.push_back(s.speed), powers.push_back(s.power);
  f.x_edges = nice_range(speeds, 8).ticks;
  f.y_edges = nice_range(powers, 8).ticks;
  const std::size_t nx = f.x_edges.size() - 1, ny = f.y_edges.size() - 1;
  std::vector<double> sums(nx * ny, 0.0);
  f.counts.assign(nx * ny, 0);
  const double range = hi - lo;
  for (const Sample& s : samples) {
    const std::size_t i = cell_of(f.x_edges, s.speed), j = cell_of(f.y_edges, s.power);
    if (i == std::string::npos || j == std::string::npos) continue;
    sums[i * ny + j] += s.r;
    ++f.counts[i * ny + j];
  }
  f.values.assign(nx * ny, kNaN);
  for (std::size_t c = 0; c < sums.size(); ++c)
    if (f.counts[c] > 0 && range > 0) f.values[c] = 100 * sums[c] / f.counts[c] / range;
  return f;
}

}  // namespace lever::cli
