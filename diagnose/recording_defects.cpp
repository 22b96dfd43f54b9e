#include "diagnose/recording_defects.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <utility>

namespace lever::diagnose {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

using Span = std::pair<std::size_t, std::size_t>;  // sample indices [first, end)

// Thresholds, each relative to a statistic of the recording itself (see the rules below).
constexpr double kNoisyCurvature = 0.15;      // noisy: median |2nd difference| over this share of the typical step
constexpr double kGapSteps = 5.0;             // a gap: more than this many median time steps ...
constexpr double kGapSeconds = 0.5;           // ... and more than this
constexpr double kSpikeSigmas = 8.0;          // a spike jumps this many local sigmas away ...
constexpr double kSpikeReturnSigmas = 3.0;    // ... and comes back to within this many of the level before
constexpr double kSpikeReturnShare = 0.25;    // ... or within this share of its height, on a ramp
constexpr double kSpikeWindowSeconds = 5.0;   // the local scale: first differences within this either side
constexpr double kMadToSigma = 1.4826;        // median |x| of a normal variable times this is its sigma
constexpr double kInterpolatedSeconds = 3.0;  // a filled stretch lasts at least this ...
constexpr double kInterpolatedUsual = 3.0;    // ... and this many times the channel's usual straight stretch
constexpr double kStuckRuns = 20.0;           // a stuck run is this many times the channel's usual run ...
constexpr double kStuckSeconds = 10.0;        // ... and at least this long while the car drives
constexpr double kDrivingShare = 0.1;         // driving: above this share of the recording's high speed

// ---- statistics -------------------------------------------------------------------------------

double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return kMissing;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(q * double(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

double median_of(std::vector<double> v) { return quantile_of(std::move(v), 0.5); }

bool present(double x) { return std::isfinite(x); }

double median_time_step(const std::vector<double>& time) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < time.size(); ++k) steps.push_back(time[k] - time[k - 1]);
  return median_of(std::move(steps));
}

// Samples in `seconds` at the recording's median step, at least 1.
std::size_t samples_in(double seconds, double step) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(seconds / step - 1e-9)));
}

// Calls `visit(begin, end)` for every maximal run [begin, end) of indices where `in_run(k)` holds.
void for_each_run(std::size_t n, const std::function<bool(std::size_t)>& in_run,
                  const std::function<void(std::size_t, std::size_t)>& visit) {
  for (std::size_t k = 0; k < n;) {
    if (!in_run(k)) {
      ++k;
      continue;
    }
    std::size_t end = k + 1;
    while (end < n && in_run(end)) ++end;
    visit(k, end);
    k = end;
  }
}

// Calls `visit(begin, end)` for every run [begin, end) of identical present values.
void for_each_constant_run(const std::vector<double>& x, const std::function<void(std::size_t, std::size_t)>& visit) {
  for (std::size_t k = 0; k < x.size();) {
    std::size_t end = k + 1;
    if (present(x[k])) {
      while (end < x.size() && x[end] == x[k]) ++end;
      visit(k, end);
    }
    k = end;
  }
}

// |x[k+1] - x[k]| where both are present and differ: the steps the channel takes.
std::vector<double> nonzero_steps(const std::vector<double>& x) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double d = std::abs(x[k] - x[k - 1]);
    if (present(d) && d > 0) steps.push_back(d);
  }
  return steps;
}

// What a channel usually does, from its own samples: the scale every rule compares against.
struct ChannelProfile {
  double typical_step = 0;    // median nonzero |first difference|: 0 for a constant channel
  double resolution = 0;      // its smallest step: the quantum of a quantized log
  double tolerance = 0;       // a |second difference| at most this is a straight line at the channel's resolution
  bool noisy = false;         // while it changes, its second differences are neither straight nor small
  std::size_t usual_run = 1;  // the run of identical values a typical sample sits in
};

// The length of run the median sample sits in (runs weighted by their samples): a channel
// quantized to long plateaus (SOC) has a long usual run, a noisy one a run of 1 or 2.
std::size_t usual_run_length(const std::vector<double>& x) {
  std::vector<std::size_t> runs;
  std::size_t samples = 0;
  for_each_constant_run(x, [&](std::size_t b, std::size_t e) {
    runs.push_back(e - b);
    samples += e - b;
  });
  std::sort(runs.begin(), runs.end());
  std::size_t seen = 0;
  for (std::size_t r : runs)
    if ((seen += r) * 2 >= samples) return r;
  return 1;
}

// Median |second difference| at the samples where the channel changes (a standstill's constant
// stretches would otherwise make any channel look straight).
double median_changing_curvature(const std::vector<double>& x) {
  std::vector<double> curvature;
  for (std::size_t k = 1; k + 1 < x.size(); ++k) {
    const double before = x[k] - x[k - 1], after = x[k + 1] - x[k];
    if (present(before) && present(after) && (before != 0 || after != 0)) curvature.push_back(std::abs(after - before));
  }
  return curvature.empty() ? 0.0 : median_of(std::move(curvature));
}

ChannelProfile profile_channel(const std::vector<double>& x) {
  ChannelProfile profile;
  std::vector<double> steps = nonzero_steps(x);
  if (steps.empty()) return profile;
  profile.typical_step = median_of(steps);
  // The resolution is the smallest step the channel takes (0.01 A for a current logged with two
  // decimals), ignoring float round-off of values written at full precision. Values rounded to it
  // and lying on a line have second differences of at most two resolutions; the relative term
  // absorbs round-off.
  double resolution = profile.typical_step;
  for (double s : steps)
    if (s > 1e-9 * profile.typical_step) resolution = std::min(resolution, s);
  profile.resolution = resolution;
  profile.tolerance = 2.0 * resolution * (1 + 1e-9) + 1e-6 * profile.typical_step;
  // Noise makes second differences as large as first ones (white noise: 1.7 times); a smooth
  // signal's slope changes by a small fraction of a step per sample (a drive table: 0.05 of it,
  // the i3's voltage, current, speed and torque: 0.3 to 0.8).
  const double curvature = median_changing_curvature(x);
  profile.noisy = curvature > profile.tolerance && curvature > kNoisyCurvature * profile.typical_step;
  profile.usual_run = usual_run_length(x);
  return profile;
}

// ---- words ------------------------------------------------------------------------------------

std::string fixed(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string significant(double v) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string seconds_text(double s) { return fixed(s, 1) + " s"; }

// A value of the column in its own unit, as the recording wrote it ("388.4 V").
std::string level_text(const RecordingColumn& column, double si) {
  const double value = (si - column.unit.offset) / column.unit.scale;
  return significant(value) + (column.unit_text.empty() ? "" : " " + column.unit_text);
}

// A difference of the column in its own unit (no offset).
std::string change_text(const RecordingColumn& column, double si) {
  return significant(si / column.unit.scale) + (column.unit_text.empty() ? "" : " " + column.unit_text);
}

RecordingDefect defect_over(const RecordingColumn& column, const std::string& kind, const std::vector<double>& time,
                            std::size_t begin, std::size_t end, std::string detail) {
  return RecordingDefect{column.name, kind, time[begin], time[end - 1], end - begin, std::move(detail)};
}

// ---- gap --------------------------------------------------------------------------------------

// A gap: a time step over 5 median steps and over 0.5 s. A logger's jitter stays within a step or
// two; a missing stretch is many. The 0.5 s keeps a 1 Hz log's occasional double step out of it.
std::vector<RecordingDefect> find_gaps(const std::vector<double>& time) {
  std::vector<RecordingDefect> gaps;
  if (time.size() < 3) return gaps;
  const double step = median_time_step(time);
  const double limit = std::max(kGapSteps * step, kGapSeconds);
  for (std::size_t k = 1; k < time.size(); ++k) {
    const double dt = time[k] - time[k - 1];
    if (dt > limit)
      gaps.push_back(RecordingDefect{"", "gap", time[k - 1], time[k], 0,
                                     "no sample for " + seconds_text(dt) + " where the recording's step is " +
                                         fixed(step, 2) + " s"});
  }
  return gaps;
}

// ---- spike ------------------------------------------------------------------------------------

// The channel's local scale at sample k: the robust sigma of its first differences (median
// |difference| over 5 s either side), never below the channel's typical step, so that a quantized
// channel (SOC toggling between two 0.1 % levels) or a quiet stretch cannot make its ordinary
// one-step moves look large.
double local_scale(const std::vector<double>& x, std::size_t k, std::size_t half_window, double typical_step) {
  std::vector<double> steps;
  const std::size_t first = k > half_window ? k - half_window : 1;
  const std::size_t last = std::min(x.size() - 1, k + half_window);
  for (std::size_t j = first; j <= last; ++j) {
    const double d = std::abs(x[j] - x[j - 1]);
    if (present(d)) steps.push_back(d);
  }
  const double mad = steps.empty() ? 0.0 : median_of(std::move(steps));
  return std::max(kMadToSigma * mad, typical_step);
}

// A candidate spike of `width` samples (1 or 2) starting at k: how far it jumped away (the
// smaller of the jump in and the jump out, which must have opposite signs) and how far from the
// level before the channel came back. Zero height when it is no excursion.
struct Excursion {
  double height = 0, away = 0, back = 0, outside = 0;
};

Excursion excursion_at(const std::vector<double>& x, std::size_t k, std::size_t width) {
  if (k == 0 || k + width >= x.size()) return {};
  const double before = x[k - 1], first = x[k], last = x[k + width - 1], after = x[k + width];
  if (!present(before) || !present(first) || !present(last) || !present(after)) return {};
  const double jump_in = first - before, jump_out = after - last;
  if (jump_in * jump_out >= 0) return {};
  const double height = std::min(std::abs(jump_in), std::abs(jump_out));
  // Two samples form one excursion only when they sit together, away from the level around them.
  if (width == 2 && std::abs(last - first) > 0.5 * height) return {};
  // The steps just outside it, into the sample before and out of the sample after: an isolated
  // glitch leaves its neighbours at their level, a real swing (a torque dip over five samples) is
  // already moving there.
  const double outside = k >= 2 && k + width + 1 < x.size()
                             ? std::max(std::abs(before - x[k - 2]), std::abs(x[k + width + 1] - after))
                             : kMissing;
  return Excursion{height, jump_in, std::abs(after - before), outside};
}

// How many local sigmas a spike stands out by. A column the map low-passes (an accelerometer
// under the car's vibration) is compared filtered: a sample's excursion there moves the compared
// value by about sqrt(step / (2 tau)) of what it moves the filtered noise, so the same 8 sigmas
// are asked of it as compared. A 10-sigma jolt of the i3's accelerometer on a bump is physics
// the filter was asked to take away; a corrupted sample hundreds of sigmas out is not.
double spike_sigmas(const RecordingColumn& column, double step) {
  return kSpikeSigmas * std::max(1.0, std::sqrt(2.0 * column.lowpass_s / step));
}

// A spike: 1 or 2 samples more than 8 local sigmas (spike_sigmas) away from both neighbours, back within 3 sigmas
// (or a quarter of the spike's height, where the channel ramps: a voltage moving 0.5 V a sample)
// of the level before right after, the neighbours themselves as close to theirs. Fast channels
// (current, torque) do jump by many sigmas, but a real load change stays changed for longer than
// 0.2 s; a logger's glitch comes straight back.
std::vector<RecordingDefect> find_spikes(const RecordingColumn& column, const std::vector<double>& time,
                                         const ChannelProfile& profile) {
  std::vector<RecordingDefect> spikes;
  const std::vector<double>& x = column.values;
  if (profile.typical_step <= 0) return spikes;
  const double step = median_time_step(time), sigmas = spike_sigmas(column, step);
  const std::size_t half_window = samples_in(kSpikeWindowSeconds, step);
  for (std::size_t k = 1; k + 1 < x.size(); ++k) {
    for (std::size_t width = 1; width <= 2; ++width) {
      const Excursion e = excursion_at(x, k, width);
      if (e.height <= sigmas * profile.typical_step) continue;  // cheap test before the local scale
      const double sigma = local_scale(x, k, half_window, profile.typical_step);
      const double level = std::max(kSpikeReturnSigmas * sigma, kSpikeReturnShare * e.height);
      if (e.height <= sigmas * sigma || e.back > level || !(e.outside <= level)) continue;
      spikes.push_back(defect_over(column, "spike", time, k, k + width,
                                   std::to_string(width) + (width == 1 ? " sample jumps " : " samples jump ") +
                                       change_text(column, e.away) + " away and straight back, " +
                                       fixed(e.height / sigma, 0) + " times the channel's local scale of " +
                                       change_text(column, sigma)));
      k += width;  // the samples after it are the level it returned to
      break;
    }
  }
  return spikes;
}

// ---- interpolated -----------------------------------------------------------------------------

// Straight stretches [begin, end) of sample indices: each sample lies on the line through its two
// neighbours, within the channel's tolerance.
std::vector<Span> straight_stretches(const std::vector<double>& x, double tolerance) {
  const auto straight = [&](std::size_t k) {
    if (k == 0 || k + 1 >= x.size()) return false;
    const double curvature = x[k + 1] - 2 * x[k] + x[k - 1];
    return present(curvature) && std::abs(curvature) <= tolerance;
  };
  std::vector<Span> stretches;
  for_each_run(x.size(), straight, [&](std::size_t b, std::size_t e) { stretches.emplace_back(b, e); });
  return stretches;
}

// Whether x[first..last] (present: they closed a straight stretch) is a line drawn between its two
// ends: every sample within the tolerance of the chord, at a slope of at least one resolution per
// sample. Slower, rounding turns any drift into a staircase that looks straight whatever made it
// (a parked car's current creeping by 0.01 A in 20 s), so a slower chord counts only where the car
// drives all along it (`driving`) and its ends are more than the tolerance apart: there a noisy
// channel does not creep, and a speed filled between 47.1 and 45.4 km/h over 20 s is a logger's.
// A quiet signal that wanders by a step or two passes the second differences but not the chord; a
// stretch that does not move at all is a constant, the stuck rule's.
bool is_chord(const std::vector<double>& x, std::size_t first, std::size_t last, const ChannelProfile& profile,
              bool driving) {
  const double slope = (x[last] - x[first]) / double(last - first);
  const bool slow = std::abs(slope) < profile.resolution;
  if (slow && (!driving || std::abs(x[last] - x[first]) <= profile.tolerance)) return false;
  for (std::size_t k = first + 1; k < last; ++k)
    if (std::abs(x[k] - (x[first] + slope * double(k - first))) > profile.tolerance) return false;
  return true;
}

// Whether the car drives at every sample of [first, last] (never when no column says it moves).
bool drives_throughout(const std::vector<bool>& moving, std::size_t first, std::size_t last) {
  if (moving.empty()) return false;
  return std::all_of(moving.begin() + std::ptrdiff_t(first), moving.begin() + std::ptrdiff_t(last) + 1,
                     [](bool m) { return m; });
}

// The samples [b, e) of a straight stretch that a chord fills: the whole stretch, else the longest
// with up to 2 samples dropped at either end (real samples next to a filled line continue it
// within the tolerance now and then); empty when no chord fits.
Span filled_part(const std::vector<double>& x, Span stretch, const ChannelProfile& profile,
                 const std::vector<bool>& moving) {
  constexpr std::size_t kTrim = 2;
  Span best{0, 0};
  for (std::size_t front = 0; front <= kTrim; ++front)
    for (std::size_t back = 0; back <= kTrim; ++back) {
      const std::size_t b = stretch.first + front, e = stretch.second - std::min(back, stretch.second);
      if (e <= b + 1 || e - b <= best.second - best.first) continue;
      if (is_chord(x, b - 1, e, profile, drives_throughout(moving, b - 1, e))) best = {b, e};
    }
  return best;
}

// The median |second difference| over samples [first, end), NaN when none is present.
double median_curvature(const std::vector<double>& x, std::size_t first, std::size_t end) {
  std::vector<double> curvature;
  for (std::size_t k = std::max<std::size_t>(first, 1); k < end && k + 1 < x.size(); ++k) {
    const double c = x[k + 1] - 2 * x[k] + x[k - 1];
    if (present(c)) curvature.push_back(std::abs(c));
  }
  return curvature.empty() ? kMissing : median_of(std::move(curvature));
}

// Whether the channel is noisy just around [first, last]: over `window` samples on each side the
// recording has, the median |second difference| is above one resolution (a line rounded to the
// resolution has second differences of 0 or one resolution, rarely two). A noisy channel has quiet
// spells where a straight stretch is its nature (a car creeping to a stop, standing still); a
// filled dropout is straight where the channel on both sides of it is not.
bool noisy_around(const std::vector<double>& x, std::size_t first, std::size_t last, std::size_t window,
                  double resolution) {
  const double level = resolution * (1 + 1e-6);
  const double before = median_curvature(x, first > window ? first - window : 0, first);
  const double after = median_curvature(x, last + 1, last + 1 + window);
  if (std::isnan(before) && std::isnan(after)) return false;
  return (std::isnan(before) || before > level) && (std::isnan(after) || after > level);
}

// Interpolated: a straight stretch (second differences within twice the resolution) of at least 3 s
// and 3 times the channel's own 99th-percentile moving straight stretch, in a channel that is noisy while it
// changes. A noisy sensor does not draw a line for 3 s; a logger filling a dropout does. A channel
// that is straight by nature (a map's elevation, a temperature the log interpolates between its
// 1 K steps) is not noisy and is never judged; a channel whose log is resampled (the i3's voltage
// has 1 s straight pieces) sets its own, longer, usual stretch. The stretch must also be a chord
// between its ends, and the channel noisy over 3 s either side of it (is_chord, noisy_around).
std::vector<RecordingDefect> find_interpolated(const RecordingColumn& column, const std::vector<double>& time,
                                               const ChannelProfile& profile, const std::vector<bool>& moving) {
  std::vector<RecordingDefect> found;
  if (!profile.noisy) return found;
  const std::vector<double>& x = column.values;
  const auto stretches = straight_stretches(x, profile.tolerance);
  // The usual length is that of stretches that move: a standstill's constants are no lines.
  std::vector<double> lengths;
  for (const auto& [b, e] : stretches)
    if (std::abs(x[e] - x[b - 1]) > profile.tolerance) lengths.push_back(double(e - b));
  const double step = median_time_step(time);
  const double usual = lengths.empty() ? 0.0 : quantile_of(lengths, 0.99);
  const double shortest = std::max(double(samples_in(kInterpolatedSeconds, step)), kInterpolatedUsual * usual);
  const std::size_t around = samples_in(kInterpolatedSeconds, step);
  for (const auto& stretch : stretches) {
    if (double(stretch.second - stretch.first) < shortest) continue;
    const auto [b, e] = filled_part(x, stretch, profile, moving);
    if (double(e - b) < shortest || !noisy_around(x, b - 1, e, around, profile.resolution)) continue;
    found.push_back(defect_over(column, "interpolated", time, b, e,
                                "a straight line from " + level_text(column, x[b - 1]) + " to " +
                                    level_text(column, x[e]) + " over " + seconds_text(time[e] - time[b - 1]) +
                                    " where the channel's straight stretches are usually at most " +
                                    seconds_text(usual * step)));
  }
  return found;
}

// ---- stuck ------------------------------------------------------------------------------------

// The columns that say whether the car moves: speeds (a unit of velocity, or the body speed and a
// drive target named as lever names them when written in SI without a unit).
std::vector<const RecordingColumn*> speed_columns(const Recording& recording) {
  const Dimension velocity = parse_unit("m/s").dim;
  std::vector<const RecordingColumn*> speeds;
  for (const RecordingColumn& c : recording.columns) {
    const bool named_speed = c.unit_text.empty() && (c.name == "body.v" || c.name.ends_with(".v_target"));
    if (c.unit.dim == velocity || named_speed) speeds.push_back(&c);
  }
  return speeds;
}

// The speed above which the car is driving, not creeping: a tenth of the recording's high speed
// (95th percentile of its moving samples). Creeping in a queue at 1 km/h draws so little current
// that a pack voltage logged in 0.1 V steps rightly stays put for seconds.
double driving_speed(const std::vector<const RecordingColumn*>& speeds) {
  std::vector<double> moving;
  for (const RecordingColumn* speed : speeds)
    for (double v : speed->values)
      if (present(v) && v > 0) moving.push_back(v);
  return moving.empty() ? 0.0 : kDrivingShare * quantile_of(std::move(moving), 0.95);
}

// Per sample, whether a speed column shows the car driving (above driving_speed). Empty when the
// recording has no speed: then no channel can be called stuck.
std::vector<bool> moving_samples(const Recording& recording) {
  const auto speeds = speed_columns(recording);
  if (speeds.empty()) return {};
  const double driving = driving_speed(speeds);
  std::vector<bool> moving(recording.time.size(), false);
  for (const RecordingColumn* speed : speeds)
    for (std::size_t k = 0; k < moving.size(); ++k)
      if (present(speed->values[k]) && speed->values[k] > driving) moving[k] = true;
  return moving;
}

// Stuck: a run of identical values in a noisy channel, longer than 20 times the channel's usual
// run, and lasting over 10 s counting only the samples where the car drives. A noisy sensor
// repeats its exact value for a sample or two; frozen, it repeats it for ever. Standing still or
// creeping (speed 0, a voltage at rest, a torque of 0) is not stuck, hence only driving time
// counts; a quantized channel (SOC held at one 0.1 % level, a temperature) has long usual runs and
// is not noisy, so its plateaus never count; nor does a noise-free drive table holding a cruise.
std::vector<RecordingDefect> find_stuck(const RecordingColumn& column, const std::vector<double>& time,
                                        const ChannelProfile& profile, const std::vector<bool>& moving) {
  std::vector<RecordingDefect> found;
  if (!profile.noisy || moving.empty()) return found;
  const double step = median_time_step(time);
  const double shortest = std::max(kStuckRuns * double(profile.usual_run), double(samples_in(kStuckSeconds, step)));
  for_each_constant_run(column.values, [&](std::size_t b, std::size_t e) {
    const auto moved = std::count(moving.begin() + std::ptrdiff_t(b), moving.begin() + std::ptrdiff_t(e), true);
    if (double(moved) < shortest) return;
    found.push_back(defect_over(column, "stuck", time, b, e,
                                "constant at " + level_text(column, column.values[b]) + " for " +
                                    seconds_text(time[e - 1] - time[b]) + " (" + seconds_text(double(moved) * step) +
                                    " of it driving) where its usual run is " +
                                    seconds_text(double(profile.usual_run) * step)));
  });
  return found;
}

// ---- all of them ------------------------------------------------------------------------------

// A column naming a DriveCycle's output drives the model: when it is a table (lever's own
// recordings) it holds a cruise and draws straight lines by nature, at any sample rate, so only
// spikes are looked for in it. Read from a log it is a copy of the measured speed, judged there.
bool drives_the_model(const RecordingColumn& column) { return column.name.ends_with(".v_target"); }

// Whether two columns hold the same samples (missing where the other is missing too).
bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(a[k] == b[k]) && !(std::isnan(a[k]) && std::isnan(b[k]))) return false;
  return true;
}

// Whether `column` repeats another column of the recording sample for sample (one log column
// feeding two model variables): its defects are that column's.
bool copies_another(const Recording& recording, const RecordingColumn& column) {
  for (const RecordingColumn& other : recording.columns)
    if (&other != &column && same_values(other.values, column.values)) return true;
  return false;
}

void find_channel_defects(const RecordingColumn& column, const std::vector<double>& time,
                          const std::vector<bool>& moving, bool judge_shape, std::vector<RecordingDefect>& out) {
  if (column.values.size() != time.size() || time.size() < 3) return;
  const ChannelProfile profile = profile_channel(column.values);
  std::vector<RecordingDefect> found = find_spikes(column, time, profile);
  if (judge_shape) {
    const std::vector<RecordingDefect> lines = find_interpolated(column, time, profile, moving);
    const std::vector<RecordingDefect> stuck = find_stuck(column, time, profile, moving);
    found.insert(found.end(), lines.begin(), lines.end());
    found.insert(found.end(), stuck.begin(), stuck.end());
  }
  out.insert(out.end(), found.begin(), found.end());
}

// The indices of `time` inside the defect's span.
Span span_indices(const std::vector<double>& time, const RecordingDefect& defect) {
  const auto first = std::lower_bound(time.begin(), time.end(), defect.t_start);
  const auto end = std::upper_bound(first, time.end(), defect.t_end);
  return {std::size_t(first - time.begin()), std::size_t(end - time.begin())};
}

}  // namespace

std::vector<RecordingDefect> find_defects(const Recording& recording) {
  std::vector<RecordingDefect> defects = find_gaps(recording.time);
  const std::vector<bool> moving = moving_samples(recording);
  for (const RecordingColumn& c : recording.columns) {
    if (drives_the_model(c) && copies_another(recording, c)) continue;
    find_channel_defects(c, recording.time, moving, !drives_the_model(c), defects);
  }
  for (const RecordingColumn& c : recording.context) find_channel_defects(c, recording.time, moving, true, defects);
  std::stable_sort(defects.begin(), defects.end(),
                   [](const RecordingDefect& a, const RecordingDefect& b) { return a.t_start < b.t_start; });
  return defects;
}

void exclude_defects(Recording& recording, const std::vector<RecordingDefect>& defects) {
  std::vector<RecordingColumn*> all;
  for (auto* columns : {&recording.columns, &recording.context})
    for (RecordingColumn& c : *columns) all.push_back(&c);
  for (const RecordingDefect& d : defects) {
    if (d.channel.empty()) continue;  // a gap: the samples around it are real
    const auto [first, end] = span_indices(recording.time, d);
    const auto named = [&](const RecordingColumn* c) { return c->name == d.channel; };
    const auto source = std::find_if(all.begin(), all.end(), named);
    if (source == all.end()) continue;
    // The defective column and every copy of it (the i3 map feeds the drive and body.v from one
    // log column): the model must not be driven by what the measurement lost.
    std::vector<RecordingColumn*> affected;
    for (RecordingColumn* c : all)
      if (c == *source || same_values(c->values, (*source)->values)) affected.push_back(c);
    for (RecordingColumn* c : affected)
      std::fill(c->values.begin() + std::ptrdiff_t(first), c->values.begin() + std::ptrdiff_t(end), kMissing);
  }
}

std::string describe_defects(const std::string& file, const std::vector<RecordingDefect>& defects) {
  if (defects.empty()) return file + ": no recording defect found\n";
  std::string text = file + ": " + std::to_string(defects.size()) +
                     (defects.size() == 1 ? " recording defect" : " recording defects") +
                     " excluded (missing samples in every figure and fit; the recording's fault, not the model's):\n";
  for (const RecordingDefect& d : defects) {
    text += "  " + (d.channel.empty() ? std::string("time") : d.channel) + ": " + d.kind + " " +
            fixed(d.t_start, 1) + "-" + fixed(d.t_end, 1) + " s";
    if (!d.channel.empty()) text += " (" + std::to_string(d.samples) + (d.samples == 1 ? " sample)" : " samples)");
    text += ": " + d.detail + "\n";
  }
  return text;
}

}  // namespace lever::diagnose
