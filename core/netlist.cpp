#include "core/netlist.hpp"

#include <filesystem>

#include "core/library.hpp"
#include "core/number_checks.hpp"
#include "core/netlist_variant.hpp"
#include "core/summary.hpp"
#include "core/toml_reader.hpp"

namespace lever {
namespace {

double read_number(const toml::node& node, const std::string& file, const std::string& what) {
  return read_finite_number(node, file, what);
}

// `s` holds the values before this table: the defaults, or a variant's base's settings.
Settings read_settings(const toml::table& t, const std::string& file, Settings s = {}) {
  expect_keys(t, file, "[settings]", {"start_time", "stop_time", "interval", "rtol", "atol", "max_step"});
  // Each key checked where it is written, so the message points at its line.
  const auto read = [&](const char* key, double& into, NumberRange range) {
    const toml::node* v = t.get(key);
    if (!v) return;
    into = read_number(*v, file, key);
    if (!range_violation(into, range).empty()) throw InputError(range_message(key, into, range), location(*v, file));
  };
  read("start_time", s.start_time, NumberRange::Finite);
  read("stop_time", s.stop_time, NumberRange::Finite);
  read("interval", s.interval, NumberRange::NonNegative);
  read("rtol", s.rtol, NumberRange::Positive);
  read("atol", s.atol, NumberRange::NonNegative);
  read("max_step", s.max_step, NumberRange::NonNegative);
  if (!(s.stop_time > s.start_time)) throw InputError("stop_time must be after start_time", location(t, file));
  return s;
}

// `open_files`: the netlists being read, a variant's bases (canonical paths), to catch a cycle.
Netlist read_netlist_file(const std::string& path, std::vector<std::string>& open_files) {
  toml::table root = parse_toml_file(path);
  if (auto base = variant_base(root, path, open_files)) {
    open_files.push_back(std::filesystem::weakly_canonical(path).string());
    Netlist net = read_netlist_file(base->path, open_files);
    open_files.pop_back();
    if (auto s = root.get("settings")) {
      const toml::table* t = s->as_table();
      if (!t) throw InputError("[settings] must be a table", location(*s, path));
      net.settings = read_settings(*t, path, net.settings);  // key by key over the base's
    }
    apply_variant(root, path, *base, net);
    return net;
  }
  Netlist net;
  net.file = path;
  net.base_dir = directory_of(path);
  expect_keys(root, path, "the netlist", kNetlistSections);
  if (auto m = root.get("model")) {
    const toml::table* t = m->as_table();
    if (!t) throw InputError("[model] must be a table", location(*m, path));
    expect_keys(*t, path, "[model]", {"name", "doc", "library"});
    if (auto n = t->get("name")) net.name = read_string(*n, path, "model name");
    if (auto l = t->get("library")) {
      const toml::array* files = l->as_array();
      if (!files) throw InputError("library must be an array of library names or file names", location(*l, path));
      for (const toml::node& f : *files)
        net.library_files.push_back(library_location(read_string(f, path, "a library"), net.base_dir, location(f, path)));
    }
  }
  if (net.name.empty()) net.name = std::filesystem::path(path).stem().string();
  if (auto s = root.get("settings")) {
    const toml::table* t = s->as_table();
    if (!t) throw InputError("[settings] must be a table", location(*s, path));
    net.settings = read_settings(*t, path);
  }
  if (auto c = root.get("components")) {
    const toml::table* t = c->as_table();
    if (!t) throw InputError("[components] must be a table of instances", location(*c, path));
    for (auto&& [key, value] : *t) {
      const std::string name(key.str());
      const toml::table* inst = value.as_table();
      if (!inst) throw InputError("component '" + name + "' must be a table with a type", location(key, path), name);
      net.components.push_back(read_instance(name, *inst, path, location(key, path)));
    }
  }
  if (auto c = root.get("connections")) net.connections = read_connections(*c, path);
  if (auto s = root.get("summary")) net.summary = read_summary(*s, path);
  return net;
}

}  // namespace

Netlist read_netlist(const std::string& path) {
  std::vector<std::string> open_files;
  Netlist net = read_netlist_file(path, open_files);
  // An empty file would otherwise be a model with nothing in it, "ok" to check and simulate.
  if (net.components.empty())
    throw InputError("the netlist has no components (a [components.NAME] table with a type each)", SourceLoc{path});
  return net;
}

}  // namespace lever
