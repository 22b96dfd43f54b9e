#include "core/value_range.hpp"

#include "core/number_text.hpp"
#include "core/toml_reader.hpp"

namespace lever {

ValueRange read_value_range(const toml::table& t, const std::string& file, const std::string& name) {
  ValueRange range;
  if (auto n = t.get("min")) range.min = read_value(*n, file, "min of '" + name + "'");
  if (auto n = t.get("max")) range.max = read_value(*n, file, "max of '" + name + "'");
  return range;
}

std::string bounds_violation(double value, const Bounds& b, bool slack) {
  if (value < b.min - (slack ? bound_slack(b.min) : 0.0)) return "is below its min " + number_text(b.min);
  if (value > b.max + (slack ? bound_slack(b.max) : 0.0)) return "is above its max " + number_text(b.max);
  return {};
}

}  // namespace lever
