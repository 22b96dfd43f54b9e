#include "apps/lever/parameter_listing.hpp"

#include <algorithm>

#include "core/number_text.hpp"

namespace lever::cli {

void print_parameters(std::ostream& out, const FlatSystem& sys) {
  const auto tunable = std::count_if(sys.parameters.begin(), sys.parameters.end(),
                                     [](const FlatParameter& p) { return p.tunable && !p.derived; });
  out << "parameters (" << sys.parameters.size() << ", " << tunable << " tunable):\n";
  const auto name = [&](VarId v) { return sys.variables[v].name; };
  for (const FlatParameter& p : sys.parameters) {
    out << "  " << p.name << " = " << number_text(p.value);
    if (!p.unit.empty()) out << " [" << p.unit << "]";
    if (p.derived) out << "  derived = " << sys.pool.to_string(p.value_expr, name);
    if (p.tunable) out << (p.derived ? "" : "  tunable") << "\n";
    else out << "  structural: " << p.structural_reason << "\n";
  }
}

}  // namespace lever::cli
