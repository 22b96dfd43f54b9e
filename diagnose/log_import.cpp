#include "diagnose/log_import.hpp"
#include "core/input_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>

#include "core/name_list.hpp"
#include "core/close_names.hpp"

namespace lever::diagnose {
namespace {

constexpr char kSeparators[] = {',', ';', '\t'};

struct LogHeader {
  std::string file;
  int line = 0;
  char separator = ',';
  std::vector<std::string> cells;  // UTF-8, trimmed
};

bool valid_utf8(std::string_view text) {
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char lead = text[k];
    const int length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || k + length > text.size()) return false;
    for (int c = 1; c < length; ++c)
      if ((static_cast<unsigned char>(text[k + c]) >> 6) != 0x2) return false;
    k += length;
  }
  return true;
}

std::string latin1_to_utf8(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const unsigned char byte = c;
    if (byte < 0x80) {
      out += c;
    } else {
      out += static_cast<char>(0xC0 | (byte >> 6));
      out += static_cast<char>(0x80 | (byte & 0x3F));
    }
  }
  return out;
}

std::string decoded_header(const std::string& line, const LogMap& map, const SourceLoc& where) {
  const bool utf8 = valid_utf8(line);
  if (map.encoding == LogEncoding::Utf8 && !utf8)
    throw InputError("the header line is not valid UTF-8 (" + map.file +
                         " says encoding = \"utf-8\"); write \"latin-1\" or \"auto\"",
                     where);
  return map.encoding == LogEncoding::Latin1 || !utf8 ? latin1_to_utf8(line) : line;
}

// The separator the map names, else the candidate that splits the header into the most fields.
char header_separator(const std::string& line, const LogMap& map) {
  if (map.separator != 0) return map.separator;
  char best = kSeparators[0];
  std::size_t most = 0;
  for (const char candidate : kSeparators) {
    const std::size_t fields = table::split_cells(line, candidate).size();
    if (fields > most) best = candidate, most = fields;
  }
  return best;
}

// Leaves `in` at the first data row.
LogHeader read_log_header(std::istream& in, const std::string& path, const LogMap& map) {
  LogHeader header;
  header.file = path;
  std::string line;
  if (!table::read_header_line(in, line, header.line)) throw InputError("the log has no header row", SourceLoc{path, 0, 0});
  const std::string text = decoded_header(line, map, SourceLoc{path, header.line, 0});
  header.separator = header_separator(text, map);
  for (const std::string_view cell : table::split_cells(text, header.separator)) header.cells.emplace_back(cell);
  return header;
}

std::ifstream open_log(const std::string& path) {
  require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the log", SourceLoc{path, 0, 0});
  return in;
}

// The name part of a header, as matching compares it: before '[', trimmed, spaces collapsed, lower case.
std::string name_key(std::string_view text) {
  text = text.substr(0, text.find('['));
  std::string key;
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!key.empty() && key.back() != ' ') key += ' ';
    } else {
      key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  if (!key.empty() && key.back() == ' ') key.pop_back();
  return key;
}

std::string trimmed(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return std::string(text);
}

// What a header's brackets hold: "[%)" (a typo in a real log) and an unclosed "[V" read as well.
std::string header_unit_text(const std::string& cell) {
  const std::size_t open = cell.find('[');
  if (open == std::string::npos) return "";
  std::string unit = cell.substr(open + 1);
  if (const std::size_t close = unit.find(']'); close != std::string::npos) unit.resize(close);
  else if (!unit.empty() && unit.back() == ')') unit.pop_back();
  return trimmed(unit);
}

// The header cells `wanted` names (0-based): those with the exact text, else those with the same name.
struct HeaderMatch {
  std::vector<std::size_t> cells;
  bool exact = false;
};

HeaderMatch match_header(const LogHeader& header, const std::string& wanted) {
  HeaderMatch match;
  const std::string exact = trimmed(wanted);
  for (std::size_t c = 0; c < header.cells.size(); ++c)
    if (header.cells[c] == exact) match.cells.push_back(c);
  match.exact = !match.cells.empty();
  if (match.exact) return match;
  for (std::size_t c = 0; c < header.cells.size(); ++c)
    if (log_column_matches(header.cells[c], wanted)) match.cells.push_back(c);
  return match;
}

// The one header cell `wanted` names (a repeated exact header: the first). Missing or
// ambiguous: InputError at the header line.
std::size_t find_log_column(const LogHeader& header, const std::string& wanted, const std::string& what) {
  const HeaderMatch match = match_header(header, wanted);
  if (match.exact || match.cells.size() == 1) return match.cells.front();
  const SourceLoc header_loc{header.file, header.line, 0};
  if (match.cells.empty()) {
    const std::vector<std::string> close = close_names(trimmed(wanted), header.cells);
    throw InputError("the log has no column '" + trimmed(wanted) + "' (" + what + ")" +
                         (close.empty() ? std::string() : "; close header names: " + name_list(close)),
                     header_loc);
  }
  std::vector<std::string> several;
  for (std::size_t c : match.cells) several.push_back(header.cells[c]);
  throw InputError("'" + trimmed(wanted) + "' (" + what + ") matches several log columns: " + name_list(several) +
                       "; write the exact header",
                   header_loc);
}

std::string entry_label(const MappedColumn& entry, const std::string& section) {
  return section + " '" + entry.key + "' at " + entry.where.file + ":" + std::to_string(entry.where.line);
}

// A mapped entry's column, its unit (the map's, else the header's) and its cell conversion.
RecordingColumn mapped_column(const LogHeader& header, const MappedColumn& entry, const std::string& section,
                              table::CellConversion& conversion) {
  const std::size_t cell = find_log_column(header, entry.column, entry_label(entry, section));
  RecordingColumn column;
  column.name = entry.key;
  column.header_column = int(cell + 1);
  if (entry.unit_text) {
    column.unit_text = *entry.unit_text;
    column.unit = entry.unit;
  } else {
    column.unit_text = header_unit_text(header.cells[cell]);
    column.unit = parse_log_unit(column.unit_text, "log column '" + header.cells[cell] + "'",
                                 SourceLoc{header.file, header.line, column.header_column});
  }
  conversion = table::convert_cell(section + " '" + entry.key + "' (log column '" + header.cells[cell] + "')", cell,
                                   column.unit, entry.scale, entry.offset);
  column.lowpass_s = entry.lowpass_s;
  column.drives_shaft = entry.drive_shaft;
  return column;
}

}  // namespace

bool log_column_matches(const std::string& header, const std::string& wanted) {
  if (trimmed(header) == trimmed(wanted)) return true;
  const std::string key = name_key(wanted);
  return !key.empty() && name_key(header) == key;
}

Recording read_mapped_recording(const std::string& log_path, const LogMap& map) {
  std::ifstream in = open_log(log_path);
  const LogHeader header = read_log_header(in, log_path, map);
  Recording rec;
  rec.file = log_path;
  rec.header_line = header.line;

  table::RowLayout layout;
  layout.separator = header.separator;
  layout.header_cells = header.cells.size();
  const std::size_t time_cell = find_log_column(header, map.time_column, "[log] time at " + map.file + ":" +
                                                                             std::to_string(map.time_where.line));
  const SourceLoc time_loc{log_path, header.line, int(time_cell + 1)};
  const std::string written_unit = header_unit_text(header.cells[time_cell]);
  const std::string time_unit_text = written_unit.empty() ? "s" : written_unit;
  const Unit time_unit = parse_log_unit(time_unit_text, "the time column '" + header.cells[time_cell] + "'", time_loc);
  if (!(time_unit.dim == parse_unit("s").dim))
    throw InputError("the time column '" + header.cells[time_cell] + "': unit '" + time_unit_text + "' is not a time",
                     time_loc);
  layout.time = table::convert_cell("the time column '" + header.cells[time_cell] + "'", time_cell, time_unit);

  for (const MappedColumn& entry : map.columns) {
    if (entry.optional && match_header(header, entry.column).cells.empty()) continue;
    table::CellConversion conversion;
    rec.columns.push_back(mapped_column(header, entry, "[columns]", conversion));
    rec.mapped_from[entry.key] = MappedFrom{header.cells[conversion.cell], entry.where};
    layout.columns.push_back(std::move(conversion));
  }
  for (const MappedColumn& entry : map.context) {
    if (entry.optional && match_header(header, entry.column).cells.empty()) continue;
    table::CellConversion conversion;
    rec.context.push_back(mapped_column(header, entry, "[context]", conversion));
    rec.mapped_from[entry.key] = MappedFrom{header.cells[conversion.cell], entry.where};
    layout.context.push_back(std::move(conversion));
  }
  table::read_rows(in, header.line, layout, rec);
  return rec;
}

std::vector<std::string> unmapped_log_columns(const std::string& log_path, const LogMap& map) {
  std::ifstream in = open_log(log_path);
  const LogHeader header = read_log_header(in, log_path, map);
  std::vector<std::string> named{map.time_column};
  for (const MappedColumn& entry : map.columns) named.push_back(entry.column);
  for (const MappedColumn& entry : map.context) named.push_back(entry.column);
  named.insert(named.end(), map.ignore.begin(), map.ignore.end());
  std::vector<bool> used(header.cells.size(), false);
  for (const std::string& name : named)
    for (std::size_t c : match_header(header, name).cells) used[c] = true;
  std::vector<std::string> out;
  std::set<std::string> listed;
  for (std::size_t c = 0; c < header.cells.size(); ++c)
    if (!used[c] && listed.insert(header.cells[c]).second) out.push_back(header.cells[c]);
  return out;
}

std::vector<std::string> missing_optional_columns(const std::string& log_path, const LogMap& map) {
  std::ifstream in = open_log(log_path);
  const LogHeader header = read_log_header(in, log_path, map);
  std::vector<std::string> out;
  for (const auto* entries : {&map.columns, &map.context})
    for (const MappedColumn& entry : *entries)
      if (entry.optional && match_header(header, entry.column).cells.empty())
        out.push_back("'" + trimmed(entry.column) + "' (" + entry.key + ")");
  return out;
}

std::string unmapped_columns_note(const std::vector<std::string>& log_paths, const LogMap& map) {
  std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> groups;  // unmapped columns, logs
  for (const std::string& path : log_paths) {
    std::vector<std::string> unmapped = unmapped_log_columns(path, map);
    if (unmapped.empty()) continue;
    auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == unmapped; });
    if (group == groups.end()) group = groups.insert(groups.end(), {std::move(unmapped), {}});
    group->second.push_back(path);
  }
  std::string note;
  for (const auto& [columns, logs] : groups) {
    note += "note: " + name_list(logs) + ": " + std::to_string(columns.size()) + " log column" +
            (columns.size() == 1 ? "" : "s") + " the map does not read " + (columns.size() == 1 ? "is" : "are") +
            " ignored: " + name_list(columns, columns.size()) + "\n";
  }
  for (const std::string& path : log_paths) {
    const std::vector<std::string> missing = missing_optional_columns(path, map);
    if (!missing.empty())
      note += "note: " + path + " lacks the optional column" + (missing.size() == 1 ? " " : "s ") +
              name_list(missing, missing.size()) + ": read without " + (missing.size() == 1 ? "it" : "them") + "\n";
  }
  return note;
}

}  // namespace lever::diagnose
