#include "apps/lever/plot_signals.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace lever::cli {

std::vector<double> SignalColumn::shown() const {
  std::vector<double> out(si.size());
  for (std::size_t k = 0; k < si.size(); ++k) out[k] = (si[k] - unit.offset) / unit.scale;
  return out;
}

const SignalColumn* SignalTable::find(const std::string& name) const {
  for (const SignalColumn& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

bool glob_match(const std::string& pattern, const std::string& name) {
  // Iterative, with one backtrack point per '*': linear for the patterns people write.
  std::size_t p = 0, n = 0, star = std::string::npos, resume = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<std::size_t> select_signals(const SignalTable& table, const std::string& patterns,
                                        const std::string& option) {
  std::vector<bool> chosen(table.columns.size(), false);
  std::size_t start = 0;
  while (start <= patterns.size()) {
    std::size_t end = patterns.find(',', start);
    if (end == std::string::npos) end = patterns.size();
    std::string pattern = patterns.substr(start, end - start);
    pattern.erase(0, pattern.find_first_not_of(' '));
    pattern.erase(pattern.find_last_not_of(' ') + 1);
    start = end + 1;
    if (pattern.empty()) continue;
    bool any = false;
    for (std::size_t k = 0; k < table.columns.size(); ++k)
      if (glob_match(pattern, table.columns[k].name)) chosen[k] = any = true;
    if (!any) {
      std::string some;
      for (std::size_t k = 0; k < table.columns.size() && k < 12; ++k)
        some += (k ? ", " : "") + table.columns[k].name;
      if (table.columns.size() > 12) some += ", ...";
      throw InputError(option + " '" + pattern + "': no signal of " + table.file + " matches (it has: " + some + ")");
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < chosen.size(); ++k)
    if (chosen[k]) out.push_back(k);
  return out;
}

}  // namespace lever::cli
