// Recordings for `lever diagnose`: a CSV of measured (and driving) signals against time.
// Format: docs/diagnose.md. Values are held in SI; a missing sample is NaN.
#pragma once
#include <istream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/flat_system.hpp"
#include "core/units.hpp"

namespace lever::diagnose {

struct RecordingColumn {
  std::string name;       // model variable path, as written before any "[unit]" (or the map's key)
  std::string unit_text;  // what the brackets held, "" when none (then the values are SI)
  Unit unit;              // parsed unit_text (identity when none)
  int header_column = 0;  // 1-based position in the CSV, for messages
  std::vector<double> values;  // SI, one per time; NaN where the cell was empty or NaN
  // > 0: compared as low-passed with this time constant [s] (lowpass.hpp): `values` are filtered
  // once the recording's defects are excluded (read_checked_recording), the simulation before it
  // is compared.
  double lowpass_s = 0.0;
  // A machine's measured torque (M.tau) drives its shaft (shaft_from_recording.hpp) unless the
  // column map says `drive_shaft = false`: then it is only compared.
  bool drives_shaft = true;
};

// Where a column read through a column map (log_map.hpp) came from, for messages.
struct MappedFrom {
  std::string log_column;  // the log's header text
  SourceLoc map_entry;     // the map's entry naming it
};

struct Recording {
  std::string file;
  int header_line = 0;
  std::vector<double> time;  // [s], strictly increasing
  std::vector<RecordingColumn> columns;  // every column after time, in file order
  // Recorded signals no model variable names (a map's [context], named by its keys), SI, one value
  // per time: carried for effects that may use them, never compared with the model.
  std::vector<RecordingColumn> context;
  std::map<std::string, MappedFrom> mapped_from;  // per column and context name; empty for lever's own recordings

  const RecordingColumn* find(const std::string& name) const;
  const RecordingColumn* find_context(const std::string& name) const;
};

// Reads and converts the file; checks what needs no model (time column, monotonic time, numbers,
// units that parse, at least 2 rows). Throws InputError naming file, line and column.
Recording read_recording(const std::string& path);

// Checks every column against the flattened model: it must name an observable variable (else the
// message lists close names) and its unit must have that variable's dimension. A variable
// declared without a unit is not checked (ports of signal type carry none). A mapped column's
// errors name its map entry.
void check_against_model(const Recording& recording, const FlatSystem& system,
                         const std::vector<VarId>& observable);

// The layer read_recording shares with read_mapped_recording (log_import.hpp): delimited lines
// and the rows under a header that has been read.
namespace table {

// The cells of one line split at `separator`, each trimmed of spaces, tabs and a trailing CR.
std::vector<std::string_view> split_cells(std::string_view line, char separator);

// Reads on to the first line that is neither blank nor a '#' comment, dropping a UTF-8 byte
// order mark; counts lines in `line_number`. False when the file has none.
bool read_header_line(std::istream& in, std::string& line, int& line_number);

// How a cell becomes an SI value: si = number * scale + offset.
struct CellConversion {
  std::string label;     // "column 'battery.v'", for messages
  std::size_t cell = 0;  // 0-based position in the row
  double scale = 1.0;
  double offset = 0.0;
};

// `unit` applied after `log_scale` and `log_offset` (which act in the file's own unit).
CellConversion convert_cell(std::string label, std::size_t cell, const Unit& unit, double log_scale = 1.0,
                            double log_offset = 0.0);

struct RowLayout {
  char separator = ',';
  std::size_t header_cells = 0;  // a row with more cells is an error
  CellConversion time;
  std::vector<CellConversion> columns, context;  // one per Recording::columns / ::context
};

// Reads every row after the header into `recording` (file, header_line and its columns and
// context set up, values empty): numbers, strictly increasing time, at least 2 rows.
void read_rows(std::istream& in, int line_number, const RowLayout& layout, Recording& recording);

}  // namespace table
}  // namespace lever::diagnose
