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

// `inherited`: the declaration of a partial this one refines; the fields written here replace its own.
ParameterDecl read_parameter(const std::string& name, const toml::node& node, const std::string& file,
                             const ParameterDecl* inherited = nullptr) {
  ParameterDecl p = inherited ? *inherited : ParameterDecl{};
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

VariableDecl read_variable(const std::string& name, const toml::node& node, const std::string& file,
                           const VariableDecl* inherited = nullptr) {
  VariableDecl v = inherited ? *inherited : VariableDecl{};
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

// `p = "electrical"`, or `support = { domain = "rotational", unconnected = "support.w = 0", doc = "..." }`.
PortDecl read_port(const std::string& name, const toml::node& node, const std::string& file) {
  PortDecl port;
  port.name = name;
  const toml::table* t = node.as_table();
  if (!t) {
    port.domain = read_string(node, file, "domain of port '" + name + "'");
    return port;
  }
  expect_keys(*t, file, "port '" + name + "'", {"domain", "unconnected", "doc"});
  const toml::node* domain = t->get("domain");
  if (!domain) throw InputError("port '" + name + "' needs a domain", location(*t, file));
  port.domain = read_string(*domain, file, "domain of port '" + name + "'");
  if (auto u = t->get("unconnected"))
    port.when_unconnected = {read_string(*u, file, "unconnected equation of port '" + name + "'"), location(*u, file)};
  if (auto d = t->get("doc")) port.doc = read_string(*d, file, "doc of port '" + name + "'");
  return port;
}

template <class Decl>
Decl* find_named(std::vector<Decl>& decls, const std::string& name) {
  for (Decl& d : decls) if (d.name == name) return &d;
  return nullptr;
}

std::string at(const SourceLoc& where) { return where.file + ":" + std::to_string(where.line); }
bool same_place(const SourceLoc& a, const SourceLoc& b) { return a.file == b.file && a.line == b.line && a.column == b.column; }

template <class Decl>
void by_name(std::vector<Decl>& decls) {
  std::stable_sort(decls.begin(), decls.end(), [](const Decl& a, const Decl& b) { return a.name < b.name; });
}

// Copies what `base` declares into `type`. Two partials may both bring the same declaration (both
// extend one partial); two different declarations of one name are an error.
template <class Decl>
void inherit_each(std::vector<Decl>& into, const std::vector<Decl>& from, const std::string& what,
                  const ComponentType& base, const SourceLoc& where) {
  for (const Decl& d : from) {
    Decl* have = find_named(into, d.name);
    if (!have) {
      into.push_back(d);
    } else if (!same_place(have->where, d.where)) {
      throw InputError(what + " '" + d.name + "' of partial " + base.name + " (" + at(d.where) +
                           ") is also declared by another partial (" + at(have->where) + ")",
                       where);
    }
  }
}

void inherit(ComponentType& type, const ComponentType& base, const SourceLoc& where) {
  inherit_each(type.parameters, base.parameters, "parameter", base, where);
  inherit_each(type.ports, base.ports, "port", base, where);
  inherit_each(type.variables, base.variables, "variable", base, where);
  inherit_each(type.tables, base.tables, "table", base, where);
  inherit_each(type.components, base.components, "component", base, where);
  for (const EquationDecl& e : base.equations)
    if (std::none_of(type.equations.begin(), type.equations.end(), [&](const EquationDecl& h) { return same_place(h.where, e.where); }))
      type.equations.push_back(e);
  type.connections.insert(type.connections.end(), base.connections.begin(), base.connections.end());
  for (const std::string& name : base.extends)
    if (std::find(type.extends.begin(), type.extends.end(), name) == type.extends.end()) type.extends.push_back(name);
  if (std::find(type.extends.begin(), type.extends.end(), base.name) == type.extends.end()) type.extends.push_back(base.name);
  if (type.doc.empty()) type.doc = base.doc;
}

// The names after `extends = "OnePort"` or `extends = ["OnePort", "ConditionalHeatPort"]`, each where written.
std::vector<std::pair<std::string, SourceLoc>> read_extends(const toml::node& node, const std::string& file) {
  std::vector<std::pair<std::string, SourceLoc>> out;
  if (const toml::array* list = node.as_array()) {
    for (const toml::node& n : *list) out.emplace_back(read_string(n, file, "a partial in extends"), location(n, file));
  } else {
    out.emplace_back(read_string(node, file, "extends (a partial type, or an array of them)"), location(node, file));
  }
  return out;
}

ComponentType read_type(const std::string& name, const toml::table& t, const std::string& file,
                        const SourceLoc& where, const Library::BaseLookup& base_of) {
  ComponentType type;
  type.name = name;
  type.file = file;
  type.base_dir = directory_of(file);
  type.where = where;
  expect_keys(t, file, "component type '" + name + "'",
              {"doc", "extends", "partial", "parameters", "ports", "variables", "equations", "tables", "components",
               "connections"});
  if (auto d = t.get("doc")) type.doc = read_string(*d, file, "doc");
  if (auto p = t.get("partial")) {
    if (!p->is_boolean()) throw InputError("partial must be true or false", location(*p, file));
    type.partial = p->as_boolean()->get();
  }
  if (auto e = t.get("extends"))
    for (const auto& [base, at_extends] : read_extends(*e, file)) inherit(type, base_of(base, at_extends), at_extends);
  if (auto ps = t.get("parameters")) {
    for (auto&& [k, v] : as_table(*ps, file, "parameters")) {
      const std::string n(k.str());
      if (ParameterDecl* have = find_named(type.parameters, n)) *have = read_parameter(n, v, file, have);
      else type.parameters.push_back(read_parameter(n, v, file));
    }
  }
  if (auto ps = t.get("ports")) {
    for (auto&& [k, v] : as_table(*ps, file, "ports")) {
      PortDecl port = read_port(std::string(k.str()), v, file);
      port.where = location(k, file);
      if (const PortDecl* have = find_named(type.ports, port.name))
        throw InputError("port '" + port.name + "' is already declared by a partial this type extends (" + at(have->where) + ")",
                         port.where);
      type.ports.push_back(port);
    }
  }
  if (auto vs = t.get("variables")) {
    for (auto&& [k, v] : as_table(*vs, file, "variables")) {
      const std::string n(k.str());
      if (VariableDecl* have = find_named(type.variables, n)) *have = read_variable(n, v, file, have);
      else type.variables.push_back(read_variable(n, v, file));
    }
  }
  if (auto es = t.get("equations")) {
    const toml::array* array = es->as_array();
    if (!array) throw InputError("equations must be an array of strings", location(*es, file));
    for (const toml::node& e : *array) type.equations.push_back({read_string(e, file, "an equation"), location(e, file)});
  }
  if (auto ts = t.get("tables")) {
    for (auto&& [k, v] : as_table(*ts, file, "tables")) {
      TableDecl table = read_table_decl(std::string(k.str()), v, file);
      if (TableDecl* have = find_named(type.tables, table.name)) *have = std::move(table);  // a partial's default replaced
      else type.tables.push_back(std::move(table));
    }
  }
  if (auto cs = t.get("components")) {
    for (auto&& [k, v] : as_table(*cs, file, "components")) {
      InstanceDecl inst = read_instance(std::string(k.str()), as_table(v, file, "component"), file, location(k, file));
      if (const InstanceDecl* have = find_named(type.components, inst.name))
        throw InputError("component '" + inst.name + "' is already part of a partial this type extends (" + at(have->where) + ")",
                         inst.where);
      type.components.push_back(std::move(inst));
    }
  }
  if (auto cs = t.get("connections")) {
    std::vector<ConnectionDecl> own = read_connections(*cs, file);
    type.connections.insert(type.connections.end(), own.begin(), own.end());
  }
  // in name order, as a TOML table lists them, whichever partial they come from
  by_name(type.parameters), by_name(type.ports), by_name(type.variables), by_name(type.tables), by_name(type.components);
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

void Library::add_types_of(const std::string& path) {
  // kept whole: a node copied out of its document loses its source position
  documents_.push_back(std::make_shared<toml::table>(parse_toml_file(path)));
  for (auto&& [key, value] : *documents_.back()) {
    const std::string name(key.str());
    const toml::table* t = value.as_table();
    const SourceLoc where = location(key, path);
    if (!t) throw InputError("'" + name + "' is not a component type (expected a [" + name + "] table)", where);
    const SourceLoc* first = nullptr;
    if (auto it = types_.find(name); it != types_.end()) first = &it->second.where;
    if (auto it = unread_.find(name); it != unread_.end()) first = &it->second.where;
    if (first) throw InputError("component type '" + name + "' is already defined at " + at(*first), where);
    unread_.emplace(name, UnreadType{t, path, where});
  }
}

// Reads the types added since the last call, each after the partials it extends (which may come
// from any file loaded so far). `open` holds the chain being read, to name a cycle.
const ComponentType& Library::read_unread(const std::string name, const SourceLoc wanted_at,
                                          std::vector<std::string>& open) {
  if (auto done = types_.find(name); done != types_.end()) return done->second;
  auto it = unread_.find(name);
  if (std::find(open.begin(), open.end(), name) != open.end()) {
    std::string chain;
    for (const std::string& n : open) chain += n + " -> ";
    throw InputError("cyclic extends: " + chain + name, wanted_at);
  }
  if (it == unread_.end())
    throw InputError("extends names '" + name + "', which is not a component type of the library (misspelled, or in a library file not loaded?)",
                     wanted_at);
  open.push_back(name);
  const BaseLookup base_of = [&](const std::string& base, const SourceLoc& where) -> const ComponentType& {
    return read_unread(base, where, open);
  };
  ComponentType type = read_type(name, *it->second.table, it->second.file, it->second.where, base_of);
  open.pop_back();
  unread_.erase(it);
  return types_.emplace(name, std::move(type)).first->second;
}

void Library::read_all_unread() {
  while (!unread_.empty()) {
    std::vector<std::string> open;
    const auto first = unread_.begin();
    read_unread(first->first, first->second.where, open);
  }
  documents_.clear();  // every type read
}

void Library::load_file(const std::string& path) {
  if (!loaded_.insert(std::filesystem::weakly_canonical(path).string()).second) return;
  add_types_of(path);
  read_all_unread();
}

void Library::load_directory(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  if (ec) throw InputError("cannot read component library folder: " + ec.message(), SourceLoc{dir, 0, 0});
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
    if (loaded_.insert(std::filesystem::weakly_canonical(f).string()).second) add_types_of(f);
  read_all_unread();  // a partial may be in any file of the folder
}

void Library::load(const std::string& path) {
  if (std::filesystem::is_directory(path)) load_directory(path);
  else load_file(path);
}

Library Library::standard() {
  Library lib;
  const char* env = std::getenv("LEVER_COMPONENTS");
  lib.load_directory(env && *env ? env : LEVER_COMPONENTS_DIR);
  return lib;
}

std::string Library::named_libraries_dir() {
  const char* env = std::getenv("LEVER_LIBRARIES");
  return env && *env ? env : LEVER_LIBRARIES_DIR;
}

std::vector<std::string> Library::named_libraries() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(named_libraries_dir(), ec))
    if (entry.is_directory()) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string library_location(const std::string& written, const std::string& base_dir, const SourceLoc& where) {
  namespace fs = std::filesystem;
  const bool named = written.find('/') == std::string::npos && fs::path(written).extension() != ".toml";
  if (!named) {
    fs::path p(written);
    if (p.is_relative()) p = fs::path(base_dir) / p;
    return p.string();
  }
  const fs::path dir = fs::path(Library::named_libraries_dir()) / written;
  if (!fs::is_directory(dir)) {
    std::string known;
    for (const std::string& n : Library::named_libraries()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("no library named '" + written + "' (the named libraries are: " + known +
                         "; a file of your own is written as a path ending in .toml)",
                     where);
  }
  return dir.string();
}

void use_library(Netlist& netlist, const std::string& name) {
  const std::string path = library_location(name, netlist.base_dir, SourceLoc{});
  auto& files = netlist.library_files;
  if (std::find(files.begin(), files.end(), path) == files.end()) files.push_back(path);
}

const ComponentType* Library::find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

}  // namespace lever
