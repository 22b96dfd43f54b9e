// Signals to plot from a result or a recording, whatever wrote it: names, units and samples.
#pragma once
#include <string>
#include <vector>

#include "core/units.hpp"

namespace lever::cli {

struct SignalColumn {
  std::string name;
  std::string unit_text;  // as written ("km/h"); "" with unit_known: dimensionless
  bool unit_known = false;
  Unit unit;                // shown = (SI - offset) / scale
  std::vector<double> si;   // one per time; NaN where missing
  std::vector<double> shown() const;
};

struct SignalTable {
  std::string file;  // for messages
  std::vector<double> time;  // [s]
  std::vector<SignalColumn> columns;
  const SignalColumn* find(const std::string& name) const;
};

// Whether `name` matches the glob `pattern` ('*' any run, '?' any one character).
bool glob_match(const std::string& pattern, const std::string& name);

// The columns matching any of the comma-separated patterns, once each, in table order. Throws
// InputError (naming `option` and some of the table's names) for a pattern matching none.
std::vector<std::size_t> select_signals(const SignalTable& table, const std::string& patterns,
                                        const std::string& option = "--signals");

}  // namespace lever::cli
