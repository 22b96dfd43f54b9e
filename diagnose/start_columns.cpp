#include "diagnose/start_columns.hpp"

#include "core/error.hpp"

namespace lever::diagnose {

std::vector<std::vector<double>> start_columns(const RecordingSet& set, const EffectEdit& edit, const Residuals& at,
                                               const ChannelSigma& sigma) {
  bool any = false;
  for (const auto& starts : set.inferred_starts()) any = any || !starts.empty();
  if (!any) return {};
  Residuals moved;
  try {
    moved = weighted_residuals(set.simulate(edit, kStartStep), sigma);
  } catch (const SolverError&) {
    return {};
  }
  if (moved.r.size() != at.r.size()) return {};
  std::vector<std::vector<double>> columns;
  for (std::size_t k = 0; k < set.inferred_starts().size(); ++k) {
    if (set.inferred_starts()[k].empty()) continue;
    std::vector<double> column(at.r.size(), 0.0);
    for (std::size_t e = 0; e < column.size(); ++e)
      if (at.recording[e] == static_cast<int>(k)) column[e] = moved.r[e] - at.r[e];
    columns.push_back(std::move(column));
  }
  return columns;
}

}  // namespace lever::diagnose
