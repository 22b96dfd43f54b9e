#include "diagnose/mismatch_region.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "diagnose/mismatch_component.hpp"
#include "diagnose/recording.hpp"
#include "diagnose/signal_error.hpp"

namespace lever::diagnose {
namespace {

struct BinKind {
  std::string label;
  std::function<bool(std::size_t)> holds;  // sample k falls in the bin
};

std::vector<BinKind> bins_of(const OperatingPoint& op) {
  std::vector<BinKind> kinds;
  const auto range = [](const std::vector<double>& x, double lo, double hi, double unit) {
    return [&x, lo, hi, unit](std::size_t k) { return !std::isnan(x[k]) && x[k] * unit >= lo && x[k] * unit < hi; };
  };
  const double inf = INFINITY;
  if (!op.speed.empty()) {
    // Reversing counts as slow: the lowest bin starts at -inf.
    kinds.push_back({"0-20 km/h", range(op.speed, -inf, 20, 3.6)});
    kinds.push_back({"20-50 km/h", range(op.speed, 20, 50, 3.6)});
    kinds.push_back({"50-80 km/h", range(op.speed, 50, 80, 3.6)});
    kinds.push_back({"80+ km/h", range(op.speed, 80, inf, 3.6)});
  }
  if (!op.power.empty()) {
    // Exactly zero power (a pack at rest) is neither.
    kinds.push_back({"discharging", [&op](std::size_t k) { return op.power[k] > 0; }});
    kinds.push_back({"charging", [&op](std::size_t k) { return op.power[k] < 0; }});
  }
  if (!op.temperature.empty()) {
    const std::vector<double>& T = op.temperature;
    const auto celsius = [&T](double lo, double hi) {
      return [&T, lo, hi](std::size_t k) { return !std::isnan(T[k]) && T[k] - 273.15 >= lo && T[k] - 273.15 < hi; };
    };
    kinds.push_back({"below 0 C", celsius(-inf, 0)});
    kinds.push_back({"0-15 C", celsius(0, 15)});
    kinds.push_back({"15-30 C", celsius(15, 30)});
    kinds.push_back({"30+ C", celsius(30, inf)});
  }
  return kinds;
}


// The speed (or power) bin of `signal` whose mean is farthest from 0.
const RegionBin* worst(const std::vector<RegionBin>& regions, const std::string& signal, bool speed) {
  const RegionBin* best = nullptr;
  for (const RegionBin& b : regions) {
    const bool is_speed = b.bin.find("km/h") != std::string::npos;
    const bool is_power = b.bin == "discharging" || b.bin == "charging";
    if (b.signal != signal || (speed ? !is_speed : !is_power)) continue;
    if (!best || std::abs(b.mean_normalised) > std::abs(best->mean_normalised)) best = &b;
  }
  return best;
}

std::string evidence_line(const SignalMismatch& s, double duration, const std::vector<RegionBin>& regions) {
  char line[256];
  std::snprintf(line, sizeof line, "%s: simulation %s the measurement by %.2g %% of range in %.0f s of %.0f",
                s.name.c_str(), s.flagged_mean > 0 ? "below" : "above", 100.0 * std::abs(s.flagged_mean),
                s.flagged_seconds, duration);
  std::string out = line;
  const RegionBin* speed = worst(regions, s.name, true);
  const RegionBin* power = worst(regions, s.name, false);
  if (speed || power) out += "; worst";
  if (speed) out += " at " + speed->bin;
  if (power) out += " while " + power->bin;
  return out;
}

}  // namespace

std::vector<RegionBin> bin_by_region(const OperatingPoint& op, const std::vector<SignalMismatch>& signals) {
  const std::vector<BinKind> kinds = bins_of(op);
  std::vector<RegionBin> out;
  for (const SignalMismatch& s : signals) {
    for (const BinKind& kind : kinds) {
      RegionBin b{kind.label, s.name, 0.0, 0.0, 0};
      for (std::size_t k = 0; k < s.residual.size(); ++k) {
        if (std::isnan(s.residual[k]) || !kind.holds(k)) continue;
        b.mean_residual += s.residual[k];
        ++b.samples;
      }
      if (b.samples == 0) continue;
      b.mean_residual /= double(b.samples);
      b.mean_normalised = s.scale > 0 ? b.mean_residual / s.scale : 0.0;
      out.push_back(b);
    }
  }
  return out;
}

Mismatch locate_mismatch(const SimulatedRecording& run, const WindowSettings& settings) {
  const Recording& rec = run.recording;
  Mismatch out;
  out.recording = run.path;
  out.duration = rec.time.back() - rec.time.front();
  for (std::size_t s = 0; s < run.measured.size(); ++s)
    out.signals.push_back(
        locate_in_time(run.measured[s], rec.time, rec.find(run.measured[s])->values, run.simulated[s], settings));
  OperatingPoint op;
  if (auto v = run.context.find(run.roles.speed()); v != run.context.end()) {
    op.speed = v->second;
    const bool driven = std::find(run.driven.begin(), run.driven.end(), run.roles.speed()) != run.driven.end();
    if (const RecordingColumn* measured = rec.find(run.roles.speed()); measured && !driven)
      for (std::size_t k = 0; k < op.speed.size(); ++k)
        if (!std::isnan(measured->values[k])) op.speed[k] = measured->values[k];  // the measurement where there is one
  }
  if (auto p = run.context.find(run.roles.battery_P()); p != run.context.end()) op.power = p->second;
  if (const RecordingColumn* T = rec.find(run.roles.battery_T())) op.temperature = T->values;
  out.regions = bin_by_region(op, out.signals);

  std::vector<std::vector<TimeWindow>> lists;
  for (const SignalMismatch& s : out.signals) {
    if (s.windows.empty()) continue;
    out.flagged.push_back(s.name);
    lists.push_back(s.windows);
    out.evidence.push_back(evidence_line(s, out.duration, out.regions));
  }
  out.time_windows = union_of(lists);
  const ComponentAttribution where = attribute_component(run, out.signals);
  out.component = where.component;
  for (std::size_t f = 0; f < out.flagged.size(); ++f)  // the line of the signal it was judged from says why
    if (out.flagged[f] == where.signal)
      out.evidence[f] += where.component.empty() ? "; in no component: " + where.evidence
                                                 : " in component " + where.component + " (" + where.evidence + ")";
  return out;
}

Mismatch locate_mismatch(const std::string& model_path, const std::string& recording_path,
                         const WindowSettings& settings) {
  return locate_mismatch(simulate_recording(model_path, recording_path), settings);
}

}  // namespace lever::diagnose
