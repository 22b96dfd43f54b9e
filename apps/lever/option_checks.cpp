#include "apps/lever/option_checks.hpp"

#include <charconv>

namespace lever::cli {

CLI::Validator number_in(NumberRange range) {
  const char* description = range == NumberRange::Positive      ? "POSITIVE"
                            : range == NumberRange::NonNegative ? "NONNEGATIVE"
                                                                : "FINITE";
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        double value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        // from_chars reads "nan" and "inf" as numbers: they are refused below, by range.
        if (error == std::errc::result_out_of_range) return text + " is out of range";
        if (error != std::errc() || end != text.data() + text.size()) return text + " is not a number";
        const std::string why = range_violation(value, range);
        return why.empty() ? std::string() : text + " " + why;
      },
      description);
}

}  // namespace lever::cli
