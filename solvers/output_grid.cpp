#include "solvers/output_grid.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/number_checks.hpp"

namespace lever {
namespace {

double effective_interval(const SimulationOptions& o) {
  return o.interval > 0 ? o.interval : (o.stop_time - o.start_time) / 500.0;
}

void require(const char* name, double value, NumberRange range) {
  if (!range_violation(value, range).empty()) throw InputError("simulation option " + range_message(name, value, range));
}

}  // namespace

void check_simulation_options(const SimulationOptions& o, std::size_t signals) {
  require("start_time", o.start_time, NumberRange::Finite);
  require("stop_time", o.stop_time, NumberRange::Finite);
  require("interval", o.interval, NumberRange::NonNegative);
  require("rtol", o.rtol, NumberRange::Positive);
  require("atol", o.atol, NumberRange::NonNegative);
  if (!(o.stop_time > o.start_time))
    throw InputError("the stop time " + number_text(o.stop_time) + " s is not after the start time " +
                     number_text(o.start_time) + " s");
  // Counted in doubles so that 3 s / 1e-300 s cannot overflow an integer on the way.
  const double rows = std::floor((o.stop_time - o.start_time) / effective_interval(o)) + 2.0;
  const double values = rows * static_cast<double>(signals == 0 ? 1 : signals);
  if (!(values <= kMaxOutputValues)) {
    char text[240];
    std::snprintf(text, sizeof text,
                  "the output interval %.6g s over %.6g s makes %.3g output rows of %zu signals, more than the "
                  "%.3g values a run may hold: choose a larger interval or fewer --signals",
                  effective_interval(o), o.stop_time - o.start_time, rows, signals, kMaxOutputValues);
    throw InputError(text);
  }
}

std::vector<double> output_times(const SimulationOptions& o) {
  const double interval = effective_interval(o);
  std::vector<double> times;
  const auto count = static_cast<long>(std::floor((o.stop_time - o.start_time) / interval + 1e-9));
  times.reserve(static_cast<std::size_t>(count) + 2);
  for (long k = 0; k <= count; ++k) times.push_back(o.start_time + static_cast<double>(k) * interval);
  if (o.stop_time - times.back() > 1e-9 * interval) times.push_back(o.stop_time);
  return times;
}

}  // namespace lever
