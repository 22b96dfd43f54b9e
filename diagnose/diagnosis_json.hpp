// DIR/diagnosis.json of `lever diagnose`.
#pragma once
#include <string>
#include <vector>

#include "diagnose/baseline.hpp"
#include "diagnose/diagnosis.hpp"
#include "diagnose/mismatch_region.hpp"

namespace lever::diagnose {

// {"baseline": {"FILE_NAME": {"signals": {"NAME": {"rmse": .., "nrmse": ..}}, "battery_energy_error_pct": ..}}}
// keyed by each recording's file name (no directory); figures that do not exist are null.
// With mismatches (one per recording), also "mismatch": {"signals", "time_windows", "regions" (pooled
// over recordings), "component", "evidence", "recordings": {FILE_NAME: {signals, time_windows, regions}}}.
std::string diagnosis_json(const std::vector<Baseline>& baselines, const std::vector<Mismatch>& mismatches = {});

// The whole diagnosis: the above plus "candidates", "verdict", "holdout" {before, after} and
// "revised_model" (the path as given, null when nothing was inserted); docs/diagnose.md.
std::string diagnosis_json(const Diagnosis& diagnosis, const std::string& revised_model_path);

}  // namespace lever::diagnose
