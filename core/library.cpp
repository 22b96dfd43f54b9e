#include "core/library.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "core/toml_reader.hpp"
#include "core/units.hpp"
#include "core/value_range.hpp"
#include "lever_paths.hpp"

namespace lever {
namespace {

// Declared units are coherent SI, so that a bare number always means an SI value.
std::string read_declared_unit(const toml::node& node, const std::string& file, const std::string& name) {
  const std::string text = read_string(node, file, "unit of '" + name + "'");
  try {
    if (is_coherent_si(parse_unit(text))) return text;
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (unit of '" + name + "')", location(node, file));
  }
  throw InputError("the unit of '" + name + "' must be coherent SI (like rad/s, not rpm): values can still be written as \"3000 rpm\"",
                   location(node, file));
}

const toml::table& as_table(const toml::node& node, const std::string& file, const std::string& what) {
  if (const toml::table* t = node.as_table()) return *t;
  throw InputError(what + " must be a table", location(node, file));
}

ParameterDecl read_parameter(const std::string& name, const toml::node& node, const std::string& file) {
  ParameterDecl p;
  p.name = name;
  p.where = location(node, file);
  const toml::table* t = node.as_table();
  if (!t) {  // shorthand: J = 1.0
    p.default_value = read_value(node, file, "parameter '" + name + "'");
    p.is_string = std::holds_alternative<std::string>(p.default_value->value);
    return p;
  }
  expect_keys(*t, file, "parameter '" + name + "'", {"default", "unit", "doc", "type", "min", "max"});
  p.range = read_value_range(*t, file, name);
  if (auto d = t->get("default")) p.default_value = read_value(*d, file, "default of '" + name + "'");
  if (auto u = t->get("unit")) p.unit = read_declared_unit(*u, file, name);
  if (auto d = t->get("doc")) p.doc = read_string(*d, file, "doc of '" + name + "'");
  if (auto k = t->get("type")) {
    const std::string kind = read_string(*k, file, "type of '" + name + "'");
    if (kind != "string" && kind != "real" && kind != "boolean")
      throw InputError("parameter type must be real, boolean or string, not '" + kind + "'", location(*k, file));
    p.is_string = kind == "string";
  }
  return p;
}

VariableDecl read_variable(const std::string& name, const toml::node& node, const std::string& file) {
  VariableDecl v;
  v.name = name;
  v.where = location(node, file);
  const toml::table& t = as_table(node, file, "variable '" + name + "'");
  expect_keys(t, file, "variable '" + name + "'",
              {"start", "unit", "doc", "fixed", "discrete", "prefer_state", "constraint", "min", "max"});
  v.range = read_value_range(t, file, name);
  if (auto s = t.get("start")) v.start = read_value(*s, file, "start of '" + name + "'");
  if (auto u = t.get("unit")) v.unit = read_declared_unit(*u, file, name);
  if (auto d = t.get("doc")) v.doc = read_string(*d, file, "doc of '" + name + "'");
  if (auto f = t.get("fixed")) {
    if (!f->is_boolean()) throw InputError("fixed must be true or false", location(*f, file));
    v.fixed = f->as_boolean()->get();
  }
  if (auto c = t.get("constraint")) {
    if (!c->is_boolean()) throw InputError("constraint must be true or false", location(*c, file));
    v.constraint = c->as_boolean()->get();
  }
  if (auto p = t.get("prefer_state")) {
    if (!p->is_boolean()) throw InputError("prefer_state must be true or false", location(*p, file));
    v.prefer_state = p->as_boolean()->get();
  }
  if (auto d = t.get("discrete")) {
    if (!d->is_boolean()) throw InputError("discrete must be true or false", location(*d, file));
    v.discrete = d->as_boolean()->get();
  }
  return v;
}

// A 2-D table: { file = "...", format = "grid" } or inline { u1 = [...], u2 = [...], z = [[...], ...] }.
void read_table2_decl(TableDecl& d, const toml::table& t, const std::string& file) {
  const std::string what = "2-D table '" + d.name + "'";
  expect_keys(t, file, what, {"file", "format", "u1", "u2", "z", "extrapolation", "doc"});
  d.two_dimensional = true;
  if (auto f = t.get("format")) {
    const std::string format = read_string(*f, file, "format of table '" + d.name + "'");
    if (format != "grid")
      throw InputError("format of table '" + d.name + "' must be \"grid\" (a 2-D grid CSV), not '" + format + "'",
                       location(*f, file));
    if (!t.get("file")) throw InputError(what + " has format = \"grid\" but no file", d.where);
  }
  if (auto f = t.get("file")) {
    if (!t.get("format"))
      throw InputError(what + ": a grid CSV file needs format = \"grid\"", location(*f, file));
    if (t.get("u1") || t.get("u2") || t.get("z"))
      throw InputError(what + " has both a file and inline u1/u2/z data; give one", d.where);
    d.file = read_value(*f, file, "file of table '" + d.name + "'");
  } else {
    for (const char* key : {"u1", "u2", "z"})
      if (!t.get(key)) throw InputError(what + " needs u1, u2 and z (or file with format = \"grid\"); '" + key + "' is missing", d.where);
    d.u1 = read_numbers(*t.get("u1"), file, "u1 of table '" + d.name + "'");
    d.u2 = read_numbers(*t.get("u2"), file, "u2 of table '" + d.name + "'");
    const toml::node& z = *t.get("z");
    const toml::array* rows = z.as_array();
    if (!rows) throw InputError("z of table '" + d.name + "' must be an array of rows (arrays of numbers)", location(z, file));
    if (rows->size() != d.u1.size())
      throw InputError("z of table '" + d.name + "' has " + std::to_string(rows->size()) + " rows but u1 has " +
                           std::to_string(d.u1.size()) + " breakpoints",
                       location(z, file));
    for (const toml::node& row : *rows) {
      d.z.push_back(read_numbers(row, file, "a row of z of table '" + d.name + "'"));
      if (d.z.back().size() != d.u2.size())
        throw InputError("this row of z of table '" + d.name + "' has " + std::to_string(d.z.back().size()) +
                             " values but u2 has " + std::to_string(d.u2.size()) + " breakpoints",
                         location(row, file));
    }
  }
  if (auto e = t.get("extrapolation")) d.extrapolation = read_string(*e, file, "extrapolation");
}

TableDecl read_table_decl(const std::string& name, const toml::node& node, const std::string& file) {
  TableDecl d;
  d.name = name;
  d.where = location(node, file);
  d.base_dir = directory_of(file);
  const toml::table& t = as_table(node, file, "table '" + name + "'");
  if (auto doc = t.get("doc")) d.doc = read_string(*doc, file, "doc of table '" + name + "'");
  if (t.get("format") || t.get("u1") || t.get("u2") || t.get("z")) {
    read_table2_decl(d, t, file);
    return d;
  }
  expect_keys(t, file, "table '" + name + "'",
              {"file", "x_column", "y_column", "x", "y", "interpolation", "extrapolation", "doc"});
  if (auto f = t.get("file")) d.file = read_value(*f, file, "file of table '" + name + "'");
  if (auto c = t.get("x_column")) d.x_column = read_string(*c, file, "x_column");
  if (auto c = t.get("y_column")) d.y_column = read_string(*c, file, "y_column");
  if (auto x = t.get("x")) d.x = read_numbers(*x, file, "x of table '" + name + "'");
  if (auto y = t.get("y")) d.y = read_numbers(*y, file, "y of table '" + name + "'");
  if (auto i = t.get("interpolation")) d.interpolation = read_string(*i, file, "interpolation");
  if (auto e = t.get("extrapolation")) d.extrapolation = read_string(*e, file, "extrapolation");
  if (!d.file && d.x.empty()) throw InputError("table '" + name + "' needs a file or x and y data", d.where);
  return d;
}

ComponentType read_type(const std::string& name, const toml::table& t, const std::string& file,
                        const SourceLoc& where) {
  ComponentType type;
  type.name = name;
  type.file = file;
  type.base_dir = directory_of(file);
  type.where = where;
  expect_keys(t, file, "component type '" + name + "'",
              {"doc", "parameters", "ports", "variables", "equations", "tables", "components", "connections"});
  if (auto d = t.get("doc")) type.doc = read_string(*d, file, "doc");
  if (auto ps = t.get("parameters"))
    for (auto&& [k, v] : as_table(*ps, file, "parameters")) type.parameters.push_back(read_parameter(std::string(k.str()), v, file));
  if (auto ps = t.get("ports")) {
    for (auto&& [k, v] : as_table(*ps, file, "ports")) {
      PortDecl port{std::string(k.str()), read_string(v, file, "domain of port '" + std::string(k.str()) + "'"),
                    location(k, file)};
      type.ports.push_back(port);
    }
  }
  if (auto vs = t.get("variables"))
    for (auto&& [k, v] : as_table(*vs, file, "variables")) type.variables.push_back(read_variable(std::string(k.str()), v, file));
  if (auto es = t.get("equations")) {
    const toml::array* array = es->as_array();
    if (!array) throw InputError("equations must be an array of strings", location(*es, file));
    for (const toml::node& e : *array) type.equations.push_back({read_string(e, file, "an equation"), location(e, file)});
  }
  if (auto ts = t.get("tables"))
    for (auto&& [k, v] : as_table(*ts, file, "tables")) type.tables.push_back(read_table_decl(std::string(k.str()), v, file));
  if (auto cs = t.get("components")) {
    for (auto&& [k, v] : as_table(*cs, file, "components"))
      type.components.push_back(read_instance(std::string(k.str()), as_table(v, file, "component"), file, location(k, file)));
  }
  if (auto cs = t.get("connections")) type.connections = read_connections(*cs, file);
  return type;
}

ConnectionDecl read_one_connection(const std::string& name, const toml::node& node, const std::string& file) {
  ConnectionDecl c;
  c.name = name;
  c.where = location(node, file);
  const toml::array* ends = node.as_array();
  if (!ends) throw InputError("a connection must be an array of port names like [\"r.p\", \"c.n\"]", c.where);
  for (const toml::node& e : *ends) {
    PortRefDecl end{read_string(e, file, "a connected port"), location(e, file)};
    for (const PortRefDecl& earlier : c.ends)
      if (earlier.path == end.path) throw InputError("port '" + end.path + "' is joined to itself", end.where);
    c.ends.push_back(std::move(end));
  }
  if (c.ends.size() < 2) throw InputError("a connection needs at least two ports", c.where);
  return c;
}

}  // namespace

const ParameterDecl* ComponentType::find_parameter(const std::string& n) const {
  for (const auto& p : parameters) if (p.name == n) return &p;
  return nullptr;
}
const PortDecl* ComponentType::find_port(const std::string& n) const {
  for (const auto& p : ports) if (p.name == n) return &p;
  return nullptr;
}
const VariableDecl* ComponentType::find_variable(const std::string& n) const {
  for (const auto& v : variables) if (v.name == n) return &v;
  return nullptr;
}

// `w = { start = 0, fixed = true }`; an unquoted dotted key (a.w = {...}) arrives as nested
// tables and becomes the path "a.w".
void read_start(const std::string& path, const toml::table& t, const std::string& file, const std::string& instance,
                std::map<std::string, StartOverride>& starts) {
  const bool nested = !t.empty() && std::all_of(t.begin(), t.end(), [](const auto& kv) {
    return kv.first.str() != "start" && kv.first.str() != "fixed" && kv.second.is_table();
  });
  if (nested) {
    for (auto&& [key, value] : t) read_start(path + "." + std::string(key.str()), *value.as_table(), file, instance, starts);
    return;
  }
  StartOverride s;
  s.where = location(t, file);
  expect_keys(t, file, "initial value of '" + instance + "." + path + "'", {"start", "fixed"});
  if (auto st = t.get("start")) s.start = read_value(*st, file, "start of '" + path + "'");
  if (auto f = t.get("fixed")) {
    if (!f->is_boolean()) throw InputError("fixed must be true or false", location(*f, file), instance);
    s.fixed = f->as_boolean()->get();
  }
  starts[path] = s;
}

static bool declares_table(const toml::table& t) {
  for (const char* key : {"x", "y", "file", "u1", "u2", "z", "format"})
    if (t.contains(key)) return true;
  return false;
}

InstanceDecl read_instance(const std::string& name, const toml::table& table, const std::string& file,
                           const SourceLoc& where) {
  InstanceDecl inst;
  inst.name = name;
  inst.where = where;
  auto type = table.get("type");
  if (!type) throw InputError("component '" + name + "' has no type", where, name);
  inst.type = read_string(*type, file, "type of '" + name + "'");
  inst.type_where = location(*type, file);
  for (auto&& [key, value] : table) {
    const std::string k(key.str());
    if (k == "type") continue;
    if (const toml::table* t = value.as_table()) {
      if (declares_table(*t))  // mu_pos = { x = [...], y = [...] }: replaces the type's table
        inst.tables[k] = read_table_decl(k, value, file);
      else  // w = { start = 0, fixed = true }
        read_start(k, *t, file, name, inst.starts);
    } else {
      inst.parameters[k] = read_value(value, file, "parameter '" + k + "' of '" + name + "'");
    }
  }
  return inst;
}

std::vector<ConnectionDecl> read_connections(const toml::node& node, const std::string& file) {
  std::vector<ConnectionDecl> out;
  if (const toml::array* list = node.as_array()) {
    for (const toml::node& c : *list) out.push_back(read_one_connection("", c, file));
  } else if (const toml::table* nets = node.as_table()) {
    for (auto&& [k, v] : *nets) out.push_back(read_one_connection(std::string(k.str()), v, file));
  } else {
    throw InputError("connections must be an array of port lists or a table of named nets", location(node, file));
  }
  return out;
}

void Library::load_file(const std::string& path) {
  toml::table root = parse_toml_file(path);
  for (auto&& [key, value] : root) {
    const std::string name(key.str());
    const toml::table* t = value.as_table();
    if (!t) throw InputError("'" + name + "' is not a component type (expected a [" + name + "] table)", location(key, path));
    ComponentType type = read_type(name, *t, path, location(key, path));
    if (auto it = types_.find(name); it != types_.end()) {
      const SourceLoc& first = it->second.where;
      throw InputError("component type '" + name + "' is already defined at " + first.file + ":" +
                           std::to_string(first.line),
                       type.where);
    }
    types_.emplace(name, std::move(type));
  }
}

void Library::load_directory(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  if (ec) throw InputError("cannot read component library folder: " + ec.message(), SourceLoc{dir, 0, 0});
  std::sort(files.begin(), files.end());
  for (const auto& f : files) load_file(f);
}

Library Library::standard() {
  Library lib;
  const char* env = std::getenv("LEVER_COMPONENTS");
  lib.load_directory(env && *env ? env : LEVER_COMPONENTS_DIR);
  return lib;
}

const ComponentType* Library::find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

}  // namespace lever
