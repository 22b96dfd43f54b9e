#include "core/close_names.hpp"

#include <algorithm>
#include <utility>

namespace lever {
namespace {

// Levenshtein distance, one row at a time.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<std::string> close_names(const std::string& name, const std::vector<std::string>& known,
                                     std::size_t max_names) {
  // A third of the name may be wrong (at least 2 edits): typos, not unrelated names.
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const std::string& candidate : known)
    if (const std::size_t d = edit_distance(name, candidate); d <= limit) scored.emplace_back(d, candidate);
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < max_names; ++i) out.push_back(scored[i].second);
  return out;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& known) {
  const std::vector<std::string> close = close_names(name, known, 2);
  if (close.empty()) return {};
  return " (did you mean '" + close[0] + "'" + (close.size() > 1 ? " or '" + close[1] + "'" : std::string()) + "?)";
}

}  // namespace lever
