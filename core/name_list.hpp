// "a, b, c, ... (40 in all)": lists of names in messages, cut short so a big model stays readable.
#pragma once
#include <string>
#include <vector>

namespace lever {

inline std::string name_list(const std::vector<std::string>& items, std::size_t max_items = 10) {
  std::string out;
  for (std::size_t i = 0; i < items.size() && i < max_items; ++i) out += (i ? ", " : "") + items[i];
  if (items.size() > max_items) out += ", ... (" + std::to_string(items.size()) + " in all)";
  return out;
}

}  // namespace lever
