// Reading a foreign log through a column map (log_map.hpp) as a Recording: time in s, columns
// named by model variables, SI values, plus the map's [context] signals. Format and matching
// rules: docs/diagnose.md, "Foreign logs: --map".
#pragma once
#include <string>
#include <vector>

#include "diagnose/log_map.hpp"
#include "diagnose/recording.hpp"

namespace lever::diagnose {

// The log read through `map`: every [columns] entry becomes a column named by its model
// variable (check_against_model then checks those names against a model), every [context]
// entry a context column; other log columns are dropped. A mapped column missing from the log is
// an InputError naming the log's header line and its close header names, unless the entry is
// `optional` (the recording then lacks that column).
Recording read_mapped_recording(const std::string& log_path, const LogMap& map);

// The log's header columns that `map` neither reads nor ignores, in log order without repeats:
// what a run lists once in a note. Reads the header only.
std::vector<std::string> unmapped_log_columns(const std::string& log_path, const LogMap& map);

// One note line per distinct list of unmapped_log_columns over the logs ("note: a.csv, b.csv: 3
// log columns the map does not read are ignored: x, y, z"), then one per log that lacks an
// optional entry's column; "" when every column is read or ignored and none is missing.
std::string unmapped_columns_note(const std::vector<std::string>& log_paths, const LogMap& map);

// The header names `wanted` matches: the exact text (trimmed), else the same name before '['
// with spacing and letter case aside ("Battery Temperature [°C]" matches "battery  temperature
// [degC]", "max. SoC" matches "max. SoC [%)"). True when they match.
bool log_column_matches(const std::string& header, const std::string& wanted);

}  // namespace lever::diagnose
