// "did you mean": the known names closest to a misspelt one, for error messages.
#pragma once
#include <string>
#include <vector>

namespace lever {

// Up to `max_names` of `known` within a small edit distance of `name` (closest first).
std::vector<std::string> close_names(const std::string& name, const std::vector<std::string>& known,
                                     std::size_t max_names = 5);

// " (did you mean 'a' or 'b'?)" for the closest of `known`, or "" when none is close.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& known);

}  // namespace lever
