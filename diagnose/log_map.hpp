// A column map (docs/diagnose.md, "Foreign logs: --map"): how a log whose columns are nothing like
// model variable names is read as a recording. TOML: [log] says how the file is written, [columns]
// which log column each model variable is, [context] recorded signals no model variable names.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"

namespace lever::diagnose {

enum class LogEncoding { Auto, Utf8, Latin1 };  // Auto: a header that is not valid UTF-8 is Latin-1

struct MappedColumn {
  std::string key;       // the model variable (in [columns]) or the context name (in [context])
  std::string column;    // the log's header, as the map writes it
  std::optional<std::string> unit_text;  // overrides the header's brackets when given
  Unit unit;             // parsed unit_text
  double scale = 1.0;    // log value * scale + offset, in the log's unit, before conversion to SI
  double offset = 0.0;
  bool optional = false; // a log without the column is read without it (a note says so), not refused
  double lowpass_s = 0.0;  // > 0: compared as low-passed with this time constant [s] (lowpass.hpp)
  bool drive_shaft = true; // false: a machine's torque column is compared only, never drives the shaft
  SourceLoc where;       // the entry in the map
};

struct LogMap {
  std::string file;
  char separator = 0;    // ',', ';' or '\t'; 0: detected from the header line
  LogEncoding encoding = LogEncoding::Auto;
  std::string time_column;
  SourceLoc time_where;
  std::vector<std::string> ignore;    // dropped without a note
  std::vector<MappedColumn> columns;  // in the map's order
  std::vector<MappedColumn> context;
};

// Reads and checks the map: known keys, a time column, each entry's column, unit (must parse),
// scale and offset. InputError naming the map's line and column otherwise.
LogMap read_log_map(const std::string& path);

// A log's unit spelling as parse_unit reads it ("-" is dimensionless); InputError at `where`
// (the map's unit string, or the log's header cell) when it does not parse.
Unit parse_log_unit(const std::string& text, const std::string& what, const SourceLoc& where);

}  // namespace lever::diagnose
