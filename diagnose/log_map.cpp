#include "diagnose/log_map.hpp"

#include <cmath>
#include <algorithm>

#include "core/toml_reader.hpp"

namespace lever::diagnose {
namespace {

double read_number(const toml::node& node, const std::string& file, const std::string& what) {
  return read_finite_number(node, file, what);
}

// A true/false key of an entry, `fallback` when absent.
bool read_flag(const toml::table& entry, const std::string& key, const std::string& file, const std::string& what,
               bool fallback) {
  const toml::node* n = entry.get(key);
  if (!n) return fallback;
  if (!n->is_boolean()) throw InputError(what + " " + key + " must be true or false", location(*n, file));
  return *n->value<bool>();
}

// A time constant: "10 s" (any time unit) or a bare number of seconds; > 0.
double read_time(const toml::node& node, const std::string& file, const std::string& what) {
  double seconds = 0.0;
  if (node.is_string()) {
    const std::string text = read_string(node, file, what);
    Quantity q;
    try {
      q = parse_quantity(text);
    } catch (const InputError& e) {
      throw InputError(what + " '" + text + "': " + e.what(), location(node, file));
    }
    if (q.has_unit && !(q.dim == parse_unit("s").dim))
      throw InputError(what + " '" + text + "' is not a time", location(node, file));
    seconds = q.value_si;
  } else {
    seconds = read_number(node, file, what);
  }
  if (!(seconds > 0.0) || !std::isfinite(seconds)) throw InputError(what + " must be a time above 0, and finite", location(node, file));
  return seconds;
}

char read_separator(const toml::node& node, const std::string& file) {
  const std::string text = read_string(node, file, "[log] separator");
  if (text == "auto") return 0;
  if (text == "," || text == ";" || text == "\t") return text[0];
  throw InputError("[log] separator '" + text + "': expected \",\", \";\", \"\\t\" or \"auto\"", location(node, file));
}

LogEncoding read_encoding(const toml::node& node, const std::string& file) {
  const std::string text = read_string(node, file, "[log] encoding");
  if (text == "auto") return LogEncoding::Auto;
  if (text == "utf-8") return LogEncoding::Utf8;
  if (text == "latin-1") return LogEncoding::Latin1;
  throw InputError("[log] encoding '" + text + "': expected \"utf-8\", \"latin-1\" or \"auto\"", location(node, file));
}

void read_log_section(const toml::node& node, const std::string& file, LogMap& map) {
  const toml::table* log = node.as_table();
  if (!log) throw InputError("[log] must be a table", location(node, file));
  expect_keys(*log, file, "[log]", {"separator", "encoding", "time", "ignore"});
  if (const toml::node* n = log->get("separator")) map.separator = read_separator(*n, file);
  if (const toml::node* n = log->get("encoding")) map.encoding = read_encoding(*n, file);
  const toml::node* time = log->get("time");
  if (!time) throw InputError("[log] needs time = \"<the log's time column>\"", location(node, file));
  map.time_column = read_string(*time, file, "[log] time");
  map.time_where = location(*time, file);
  if (const toml::node* n = log->get("ignore")) {
    const toml::array* names = n->as_array();
    if (!names) throw InputError("[log] ignore must be an array of column names", location(*n, file));
    for (const toml::node& name : *names) map.ignore.push_back(read_string(name, file, "[log] ignore"));
  }
}

MappedColumn read_entry(const toml::key& key, const toml::node& node, const std::string& file,
                        const std::string& section) {
  const std::string what = section + " '" + std::string(key.str()) + "'";
  const toml::table* entry = node.as_table();
  if (!entry) throw InputError(what + " must be { column = \"<log column>\" }", location(node, file));
  expect_keys(*entry, file, what, {"column", "unit", "scale", "offset", "optional", "lowpass", "drive_shaft"});
  MappedColumn out;
  out.key = std::string(key.str());
  out.where = location(key, file);
  const toml::node* column = entry->get("column");
  if (!column) throw InputError(what + " needs column = \"<log column>\"", location(node, file));
  out.column = read_string(*column, file, what + " column");
  if (const toml::node* unit = entry->get("unit")) {
    out.unit_text = read_string(*unit, file, what + " unit");
    out.unit = parse_log_unit(*out.unit_text, what, location(*unit, file));
  }
  if (const toml::node* n = entry->get("scale")) out.scale = read_number(*n, file, what + " scale");
  if (const toml::node* n = entry->get("offset")) out.offset = read_number(*n, file, what + " offset");
  out.optional = read_flag(*entry, "optional", file, what, false);
  out.drive_shaft = read_flag(*entry, "drive_shaft", file, what, true);
  if (const toml::node* n = entry->get("lowpass")) out.lowpass_s = read_time(*n, file, what + " lowpass");
  return out;
}

// The entries of [columns] or [context] in the order the map writes them (toml++ sorts keys).
std::vector<MappedColumn> read_entries(const toml::node& node, const std::string& file, const std::string& section) {
  const toml::table* entries = node.as_table();
  if (!entries) throw InputError(section + " must be a table", location(node, file));
  std::vector<MappedColumn> out;
  for (auto&& [key, value] : *entries) out.push_back(read_entry(key, value, file, section));
  std::stable_sort(out.begin(), out.end(), [](const MappedColumn& a, const MappedColumn& b) {
    return a.where.line != b.where.line ? a.where.line < b.where.line : a.where.column < b.where.column;
  });
  return out;
}

}  // namespace

Unit parse_log_unit(const std::string& text, const std::string& what, const SourceLoc& where) {
  try {
    return parse_unit(text == "-" ? "" : text);
  } catch (const InputError& e) {
    throw InputError(what + ": bad unit '" + text + "': " + e.what(), where);
  }
}

LogMap read_log_map(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  expect_keys(root, path, "the column map", {"log", "columns", "context"});
  LogMap map;
  map.file = path;
  const toml::node* log = root.get("log");
  if (!log) throw InputError("the column map needs a [log] table with time = \"<the log's time column>\"", SourceLoc{path, 1, 1});
  read_log_section(*log, path, map);
  const toml::node* columns = root.get("columns");
  if (!columns) throw InputError("the column map needs a [columns] table: \"<model variable>\" = { column = \"...\" }", SourceLoc{path, 1, 1});
  map.columns = read_entries(*columns, path, "[columns]");
  if (const toml::node* context = root.get("context")) map.context = read_entries(*context, path, "[context]");
  return map;
}

}  // namespace lever::diagnose
