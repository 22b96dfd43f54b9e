#include "core/flatten.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <set>

#include "core/domains.hpp"
#include "core/name_list.hpp"
#include "core/lower.hpp"
#include "core/parameter_scope.hpp"
#include "core/parameter_structure.hpp"
#include "core/parser.hpp"
#include "core/units.hpp"

namespace lever {
namespace {

// A table declared by a component type: its kind and its index among the tables of that kind.
struct TableRef {
  bool two_dimensional = false;
  std::uint32_t index = 0;
};

constexpr int kMaxDepth = 32;  // composite types nested deeper than this are a recursion mistake

// One side of a port as seen by connections. A composite's port has two sides: the outside
// (connected by its parent) and the inside (connected by the composite's own connections).
// Seen from inside, flow into the port from outside is flow out into the inside: sign -1.
struct Endpoint {
  std::string name;  // "inst.port"
  const Domain* domain;
  std::string component;
  VarId across = kNoVar;  // signal ports: the signal variable
  VarId through = kNoVar;
  int sign = 1;
  bool drives = false;  // signal endpoint that supplies the value of its net
  SourceLoc where;
  // A composite's output seen from inside: with no child driving it, the composite's own
  // equations define it (power = v*i); the balance check catches it if none does.
  bool composite_output = false;
};

class UnionFind {
 public:
  int add() {
    parent_.push_back(static_cast<int>(parent_.size()));
    return parent_.back();
  }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(int a, int b) { parent_[find(a)] = find(b); }

 private:
  std::vector<int> parent_;
};

class Flattener {
 public:
  Flattener(const Library& library, FlatSystem& sys) : library_(library), sys_(sys) {}

  void run(const Netlist& net) {
    root_type_.name = "netlist";
    root_type_.file = net.file;
    root_instance_.name = net.name;
    ParameterScope root_scope(root_type_, root_instance_, "", nullptr, sys_.pool, &sys_);
    sys_.variables.reserve(16 * net.components.size());  // a typical component has a dozen or so
    sys_.by_name.reserve(16 * net.components.size());
    instantiate_children(net.components, net.connections, "", nullptr, root_scope, {}, 0);
    emit_connection_equations();
    check_grounds();
    fold_structural_parameters(sys_);
  }

 private:
  // --- instances ---
  void instantiate_children(const std::vector<InstanceDecl>& children, const std::vector<ConnectionDecl>& connections,
                            const std::string& prefix, const ComponentType* owner, const ParameterScope& scope,
                            const std::map<std::string, TableRef>& owner_tables, int depth) {
    for (const InstanceDecl& child : children) instantiate(child, prefix + child.name, scope, owner_tables, depth + 1);
    for (const ConnectionDecl& c : connections) connect(c, prefix, owner);
  }

  // owner_tables: the tables of the composite this instance is part of, which its declaration
  // may hand down by name (friction = { type = "Clutch", mu_pos = "mu_pos" }).
  void instantiate(const InstanceDecl& decl, const std::string& path, const ParameterScope& parent,
                   const std::map<std::string, TableRef>& owner_tables, int depth) {
    if (depth > kMaxDepth) throw InputError("composite types nest too deeply (a type containing itself?)", decl.where, path);
    const ComponentType* type = library_.find(decl.type);
    if (!type)
      throw InputError("unknown component type '" + decl.type + "'" + suggestion(decl.type), decl.type_where, path);
    if (!instances_.insert(path).second) throw InputError("duplicate instance '" + path + "'", decl.where, path);
    sys_.instance_where[path] = decl.where;
    check_overrides(*type, decl, path);
    scopes_.push_back(std::make_unique<ParameterScope>(*type, decl, path, &parent, sys_.pool, &sys_));
    const ParameterScope& scope = *scopes_.back();

    for (const PortDecl& port : type->ports) add_port(*type, port, path, !type->components.empty());
    for (const VariableDecl& v : type->variables) add_declared_variable(v, path, scope);
    std::map<std::string, TableRef> tables;
    for (const auto& [name, table] : decl.tables)
      if (!has_table(*type, name))
        throw InputError(type->name + " has no table '" + name + "' to replace", table.where, path);
    for (const TableDecl& t : type->tables) {
      if (auto handed = decl.parameters.find(t.name); handed != decl.parameters.end()) {
        tables[t.name] = owner_table(handed->second, owner_tables, t.name, path);
        continue;
      }
      const auto replaced = decl.tables.find(t.name);
      tables[t.name] = add_table(replaced == decl.tables.end() ? t : replaced->second, path, scope);
    }
    if (type->components.empty()) sys_.components.push_back(path);
    instantiate_children(type->components, type->connections, path + ".", type, scope, tables, depth);
    // After the children: a composite's own equations may name their variables (mode = friction.mode).
    for (const EquationDecl& e : type->equations) add_equation(e, *type, path, scope, tables);
    apply_start_overrides(decl, path, parent);  // after the children: may name their variables
  }

  std::string suggestion(const std::string& name) const {
    for (const auto& [known, type] : library_.types()) {
      std::string a = known, b = name;
      std::transform(a.begin(), a.end(), a.begin(), ::tolower);
      std::transform(b.begin(), b.end(), b.begin(), ::tolower);
      if (a == b) return " (did you mean '" + known + "'?)";
    }
    return "";
  }

  TableRef owner_table(const WrittenValue& value, const std::map<std::string, TableRef>& owner_tables,
                       const std::string& table, const std::string& path) const {
    const std::string* name = std::get_if<std::string>(&value.value);
    auto it = name ? owner_tables.find(*name) : owner_tables.end();
    if (it == owner_tables.end())
      throw InputError("table '" + table + "' is replaced by { x = [...], y = [...] } or { file = \"...\" }" +
                           (owner_tables.empty() ? std::string() : ", or inside a composite by the name of one of its tables"),
                       value.where, path);
    return it->second;
  }

  static bool has_table(const ComponentType& type, const std::string& name) {
    return std::any_of(type.tables.begin(), type.tables.end(), [&](const TableDecl& t) { return t.name == name; });
  }

  void check_overrides(const ComponentType& type, const InstanceDecl& decl, const std::string& path) {
    for (const auto& [name, value] : decl.parameters) {
      if (type.find_parameter(name) || has_table(type, name)) continue;
      if (type.find_variable(name))
        throw InputError("'" + name + "' is a variable of " + type.name + ", not a parameter: give its initial value as " +
                             name + " = { start = ..., fixed = true }",
                         value.where, path);
      std::vector<std::string> names;
      for (const auto& p : type.parameters) names.push_back(p.name);
      throw InputError("unknown parameter '" + name + "' of " + type.name +
                           (names.empty() ? " (it has no parameters)" : " (parameters: " + name_list(names, 40) + ")"),
                       value.where, path);
    }
    for (const auto& [name, start] : decl.starts)
      if (type.find_parameter(name))
        throw InputError("'" + name + "' is a parameter of " + type.name + ": write " + name + " = value", start.where, path);
  }

  void add_port(const ComponentType& type, const PortDecl& port, const std::string& path, bool composite) {
    const Domain* domain = find_domain(port.domain);
    if (!domain)
      throw InputError("port '" + port.name + "' of " + type.name + " has unknown domain '" + port.domain +
                           "' (domains: " + domain_names() + ")",
                       port.where);
    const std::string name = path + "." + port.name;
    Endpoint outside{name, domain, path, kNoVar, kNoVar, 1, false, port.where};
    if (domain->is_signal) {
      outside.across = new_variable(name, path, "", port.where);
      outside.drives = domain->is_output;
    } else {
      outside.across = new_variable(name + "." + domain->across, path, domain->across_unit, port.where);
      outside.through = new_variable(name + "." + domain->through, path, domain->through_unit, port.where);
    }
    outside_[name] = add_endpoint(outside);
    if (composite) {  // the same variables seen from inside the composite
      Endpoint inside = outside;
      inside.sign = -1;
      inside.drives = domain->is_signal && !domain->is_output;
      inside.composite_output = domain->is_output;
      inside_[name] = add_endpoint(inside);
    }
  }

  VarId new_variable(const std::string& name, const std::string& component, const std::string& unit,
                     const SourceLoc& where) {
    if (sys_.find(name) != kNoVar) throw InputError("name '" + name + "' is declared twice", where, component);
    FlatVariable v;
    v.name = name;
    v.component = component;
    v.unit = unit;
    return sys_.add_variable(std::move(v));
  }

  void add_declared_variable(const VariableDecl& decl, const std::string& path, const ParameterScope& scope) {
    if (scope.has(decl.name))
      throw InputError("'" + decl.name + "' is declared both as a parameter and as a variable", decl.where, path);
    const VarId v = new_variable(path + "." + decl.name, path, decl.unit, decl.where);
    FlatVariable& var = sys_.variables[v];
    var.fixed = decl.fixed;
    var.discrete = decl.discrete;
    var.prefer_state = decl.prefer_state;
    var.constraint = decl.constraint;
    if (decl.constraint) var.doc = decl.doc;
    if (decl.start) {
      // Evaluated before writing: the parameters it reads may add variables (and move `var`).
      const double start = scope.evaluate(*decl.start, decl.unit, decl.name);
      sys_.variables[v].start = start;
      sys_.variables[v].start_given = true;
    }
  }

  void apply_start_overrides(const InstanceDecl& decl, const std::string& path, const ParameterScope& parent) {
    for (const auto& [name, start] : decl.starts) {
      const VarId v = sys_.find(path + "." + name);
      if (v == kNoVar) throw InputError("'" + decl.type + "' has no variable '" + name + "'", start.where, path);
      if (start.start) {
        // Evaluated before writing: the parameters it reads may add variables.
        const double value = parent.evaluate(*start.start, sys_.variables[v].unit, name, path);
        sys_.variables[v].start = value;
        sys_.variables[v].start_given = true;
      }
      if (start.fixed) sys_.variables[v].fixed = *start.fixed;
    }
  }

  // A table file name with ${param} expanded, relative to the file that wrote it.
  std::string table_file(const TableDecl& decl, const std::string& path, const ParameterScope& scope) {
    std::string base = decl.base_dir;
    const std::string raw = std::holds_alternative<std::string>(decl.file->value) ? std::get<std::string>(decl.file->value) : "";
    std::string file = scope.expand(raw, decl.where, &base);
    if (file.empty()) throw InputError("table '" + decl.name + "' needs a file name", decl.where, path);
    std::filesystem::path p(file);
    if (p.is_relative()) p = std::filesystem::path(base) / p;
    return p.string();
  }

  Extrapolation table_extrapolation(const TableDecl& decl, const std::string& path, const ParameterScope& scope) {
    const std::string text = scope.expand(decl.extrapolation, decl.where);
    if (text != "hold" && text != "linear")
      throw InputError("extrapolation must be 'hold' or 'linear', not '" + text + "'", decl.where, path);
    return text == "hold" ? Extrapolation::Hold : Extrapolation::Linear;
  }

  TableRef add_table(const TableDecl& decl, const std::string& path, const ParameterScope& scope) {
    if (decl.two_dimensional) return add_table2(decl, path, scope);
    auto parse_interp = [&](const std::string& text) {
      const std::string s = scope.expand(text, decl.where);
      if (s == "linear") return Interpolation::Linear;
      if (s == "smooth") return Interpolation::Smooth;
      throw InputError("interpolation must be 'linear' or 'smooth', not '" + s + "'", decl.where, path);
    };
    const Interpolation interp = parse_interp(decl.interpolation);
    const Extrapolation extrap = table_extrapolation(decl, path, scope);
    std::unique_ptr<Table1D> table;
    if (decl.file) {
      table = std::make_unique<Table1D>(Table1D::from_csv(table_file(decl, path, scope), scope.expand(decl.x_column, decl.where),
                                                          scope.expand(decl.y_column, decl.where), interp, extrap));
    } else {
      try {
        table = std::make_unique<Table1D>(decl.x, decl.y, interp, extrap);
      } catch (const std::invalid_argument& e) {
        throw InputError("table '" + decl.name + "': " + e.what(), decl.where, path);
      }
    }
    sys_.tables.push_back(std::move(table));
    sys_.table_names.push_back(path + "." + decl.name);
    return {false, static_cast<std::uint32_t>(sys_.tables.size() - 1)};
  }

  TableRef add_table2(const TableDecl& decl, const std::string& path, const ParameterScope& scope) {
    const Extrapolation extrap = table_extrapolation(decl, path, scope);
    std::unique_ptr<Table2D> table;
    if (decl.file) {
      table = std::make_unique<Table2D>(Table2D::from_grid_csv(table_file(decl, path, scope), extrap));
    } else {
      try {
        table = std::make_unique<Table2D>(decl.u1, decl.u2, decl.z, extrap);
      } catch (const std::invalid_argument& e) {
        throw InputError("table '" + decl.name + "': " + e.what(), decl.where, path);
      }
    }
    sys_.tables2.push_back(std::move(table));
    sys_.table2_names.push_back(path + "." + decl.name);
    return {true, static_cast<std::uint32_t>(sys_.tables2.size() - 1)};
  }

  void add_equation(const EquationDecl& decl, const ComponentType& type, const std::string& path,
                    const ParameterScope& scope, const std::map<std::string, TableRef>& tables) {
    LowerContext ctx;
    ctx.resolve_name = [&](const std::string& name, int column) -> ExprId {
      if (scope.has(name)) return scope.node(name, decl.where);
      const VarId v = sys_.find(path + "." + name);
      if (v != kNoVar) return sys_.pool.variable(v);
      throw InputError("unknown name '" + name + "' in an equation of " + type.name, SourceLoc{"", 0, column});
    };
    ctx.der_of = [&](VarId x) { return sys_.derivative_expression(x); };
    ctx.initial = [&] { return sys_.pool.variable(sys_.initial_flag()); };
    ctx.resolve_pre = [&](const std::string& name, int column) -> ExprId {
      const VarId v = sys_.find(path + "." + name);
      if (v == kNoVar || !sys_.variables[v].discrete)
        throw InputError("pre(" + name + ") needs a discrete variable of " + type.name, SourceLoc{"", 0, column});
      return sys_.pool.variable(sys_.pre(v));
    };
    // A table is read by the function of its kind: table1 for 1-D, table2 for 2-D.
    const auto find_table = [&](const std::string& name, int column, bool two_dimensional) -> std::uint32_t {
      auto it = tables.find(name);
      if (it == tables.end()) throw InputError("unknown table '" + name + "' in " + type.name, SourceLoc{"", 0, column});
      if (it->second.two_dimensional != two_dimensional) {
        throw InputError(it->second.two_dimensional
                             ? "table '" + name + "' is two-dimensional: read it with table2(" + name + ", u1, u2)"
                             : "table '" + name + "' is one-dimensional: read it with table1(" + name + ", x)",
                         SourceLoc{"", 0, column});
      }
      return it->second.index;
    };
    ctx.resolve_table = [&](const std::string& name, int column) { return find_table(name, column, false); };
    ctx.resolve_table2 = [&](const std::string& name, int column) { return find_table(name, column, true); };
    try {
      FlatEquation eq;
      const EquationAst& ast = parsed(decl);
      eq.residual = lower_equation(ast, sys_.pool, ctx);
      if (ast.lhs.kind == Ast::Kind::Name && !scope.has(ast.lhs.text)) eq.lhs = sys_.find(path + "." + ast.lhs.text);
      eq.component = path;
      eq.text = decl.text;
      eq.where = decl.where;
      sys_.equations.push_back(std::move(eq));
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;  // already located (a parameter value, a table file)
      SourceLoc where = decl.where;
      // decl.where points at the opening quote of the equation string
      if (e.where().column > 0) where.column += e.where().column;
      throw InputError(std::string(e.what()) + " (in \"" + decl.text + "\")", where, path);
    }
  }

  // Each equation of a type is parsed once, however many instances the type has.
  const EquationAst& parsed(const EquationDecl& decl) {
    auto it = parsed_.find(&decl);
    if (it == parsed_.end()) it = parsed_.emplace(&decl, parse_equation(decl.text)).first;
    return it->second;
  }

  // --- connections ---
  int add_endpoint(Endpoint e) {
    endpoints_.push_back(std::move(e));
    connected_.push_back(false);
    return sets_.add();
  }

  int resolve_end(const PortRefDecl& end, const std::string& prefix, const ComponentType* owner) {
    if (owner && end.path.find('.') == std::string::npos) {  // the composite's own port, seen from inside
      auto it = inside_.find(prefix.substr(0, prefix.size() - 1) + "." + end.path);
      if (it != inside_.end()) return it->second;
      throw InputError(owner->name + " has no port '" + end.path + "'", end.where, prefix.substr(0, prefix.size() - 1));
    }
    auto it = outside_.find(prefix + end.path);
    if (it != outside_.end()) return it->second;
    const std::size_t dot = end.path.rfind('.');
    const std::string inst = prefix + end.path.substr(0, dot == std::string::npos ? 0 : dot);
    if (dot == std::string::npos || !instances_.count(inst))
      throw InputError("unknown component '" + end.path.substr(0, dot) + "' in connection", end.where);
    std::vector<std::string> ports;
    for (const auto& [name, id] : outside_)
      if (name.size() > inst.size() && name.compare(0, inst.size() + 1, inst + ".") == 0 &&
          name.find('.', inst.size() + 1) == std::string::npos)
        ports.push_back(name.substr(inst.size() + 1));
    throw InputError("no port '" + end.path.substr(dot + 1) + "'" +
                         (ports.empty() ? "" : " (ports: " + name_list(ports, 40) + ")"),
                     end.where, inst);
  }

  void connect(const ConnectionDecl& c, const std::string& prefix, const ComponentType* owner) {
    const int first = resolve_end(c.ends[0], prefix, owner);
    for (std::size_t k = 0; k < c.ends.size(); ++k) {
      const int e = resolve_end(c.ends[k], prefix, owner);
      const Endpoint& a = endpoints_[first];
      const Endpoint& b = endpoints_[e];
      const bool signal_pair = a.domain->is_signal && b.domain->is_signal;
      if (a.domain != b.domain && !signal_pair)
        throw InputError("connection across domains: '" + a.name + "' is " + a.domain->name + " but '" + b.name +
                             "' is " + b.domain->name,
                         c.ends[k].where);
      connected_[e] = true;
      sets_.unite(e, first);
      if (net_where_.find(e) == net_where_.end()) net_where_[e] = {c.name, c.where};
    }
  }

  void emit_connection_equations() {
    std::map<int, std::vector<int>> nets;
    for (int e = 0; e < static_cast<int>(endpoints_.size()); ++e) nets[sets_.find(e)].push_back(e);
    for (auto& [root, members] : nets) {
      const Endpoint& first = endpoints_[members.front()];
      if (first.domain->is_signal) {
        emit_signal_net(members);
      } else if (members.size() == 1 && !connected_[members.front()]) {
        add_generated(sys_.pool.variable(first.through), first.component, first.name + "." + first.domain->through + " = 0",
                      first.where, EquationOrigin::UnconnectedPort);
      } else {
        emit_physical_net(members);
      }
    }
  }

  std::pair<std::string, SourceLoc> net_info(const std::vector<int>& members) const {
    for (int m : members)
      if (auto it = net_where_.find(m); it != net_where_.end()) return it->second;
    return {"", endpoints_[members.front()].where};
  }

  void emit_physical_net(const std::vector<int>& members) {
    auto [net_name, where] = net_info(members);
    const Endpoint& first = endpoints_[members.front()];
    std::vector<std::string> names;
    for (int m : members) names.push_back(endpoints_[m].name);
    const std::string label = net_name.empty() ? "connection " + name_list(names, 4) : "net " + net_name;
    ExprPool& pool = sys_.pool;
    ExprId flow = pool.zero();
    std::string flow_text;
    std::set<VarId> seen_across;
    for (int m : members) {
      const Endpoint& e = endpoints_[m];
      if (seen_across.insert(e.across).second && e.across != first.across)
        add_generated(pool.sub(pool.variable(e.across), pool.variable(first.across)), label,
                      e.name + "." + e.domain->across + " = " + first.name + "." + first.domain->across, where,
                      EquationOrigin::Connection);
      ExprId term = pool.variable(e.through);
      flow = e.sign > 0 ? pool.add(flow, term) : pool.sub(flow, term);
      flow_text += std::string(flow_text.empty() ? (e.sign > 0 ? "" : "-") : (e.sign > 0 ? " + " : " - ")) + e.name +
                   "." + e.domain->through;
    }
    add_generated(flow, label, flow_text + " = 0", where, EquationOrigin::Connection);
  }

  void emit_signal_net(const std::vector<int>& members) {
    std::vector<int> drivers, sinks;
    for (int m : members) (endpoints_[m].drives ? drivers : sinks).push_back(m);
    auto [net_name, where] = net_info(members);
    if (drivers.size() > 1) {
      std::vector<std::string> names;
      for (int d : drivers) names.push_back(endpoints_[d].name);
      throw InputError("signal outputs connected together: " + name_list(names), where);
    }
    if (drivers.empty()) {
      if (sinks.empty()) return;
      if (sinks.size() == 1 && endpoints_[sinks.front()].composite_output) return;
      const Endpoint& s = endpoints_[sinks.front()];
      throw InputError("signal input '" + s.name + "' is not connected to any output", sys_.instance_where[s.component],
                       s.component);
    }
    const Endpoint& d = endpoints_[drivers.front()];
    for (int s : sinks) {
      const Endpoint& e = endpoints_[s];
      if (e.across == d.across) continue;
      add_generated(sys_.pool.sub(sys_.pool.variable(e.across), sys_.pool.variable(d.across)),
                    net_name.empty() ? "signal " + d.name : "net " + net_name, e.name + " = " + d.name, where,
                    EquationOrigin::Connection);
    }
  }

  void add_generated(ExprId residual, const std::string& component, const std::string& text, const SourceLoc& where,
                     EquationOrigin origin) {
    FlatEquation eq;
    eq.residual = residual;
    eq.component = component;
    eq.text = text;
    eq.where = where;
    eq.origin = origin;
    sys_.equations.push_back(std::move(eq));
  }

  // Every electrical circuit (nets joined through components) needs a reference potential:
  // a component equation that fixes one potential by itself, as Ground's "p.v = 0" does.
  void check_grounds() {
    std::map<VarId, int> net_of_potential;
    UnionFind circuits;
    std::map<int, int> circuit_of_net;
    for (int e = 0; e < static_cast<int>(endpoints_.size()); ++e) {
      if (std::string(endpoints_[e].domain->name) != "electrical") continue;
      const int net = sets_.find(e);
      if (!circuit_of_net.count(net)) circuit_of_net[net] = circuits.add();
      net_of_potential[endpoints_[e].across] = net;
    }
    if (circuit_of_net.empty()) return;
    // Nets are joined into one circuit by the components between them, and the inside and
    // outside of a composite's port (same potential variable) are one node.
    std::map<std::string, int> first_net_of_component;
    std::map<VarId, int> circuit_of_potential;
    for (int e = 0; e < static_cast<int>(endpoints_.size()); ++e) {
      const Endpoint& ep = endpoints_[e];
      if (std::string(ep.domain->name) != "electrical") continue;
      const int circuit = circuit_of_net[sets_.find(e)];
      if (auto [it, inserted] = circuit_of_potential.emplace(ep.across, circuit); !inserted)
        circuits.unite(circuit, it->second);
      if (ep.sign < 0) continue;
      auto [it, inserted] = first_net_of_component.emplace(ep.component, circuit);
      if (!inserted) circuits.unite(circuit, it->second);
    }
    std::set<int> grounded;
    for (const FlatEquation& eq : sys_.equations) {
      if (eq.origin != EquationOrigin::Component) continue;
      std::vector<VarId> vars = sys_.pool.variables(eq.residual);
      std::erase_if(vars, [&](VarId v) { return sys_.is_parameter(v); });  // p.v = V0 fixes p.v too
      if (vars.size() == 1 && net_of_potential.count(vars[0]))
        grounded.insert(circuits.find(circuit_of_net[net_of_potential[vars[0]]]));
    }
    std::map<int, std::vector<std::string>> floating;
    for (const auto& [component, circuit] : first_net_of_component)
      if (!grounded.count(circuits.find(circuit))) floating[circuits.find(circuit)].push_back(component);
    if (!floating.empty()) {
      const auto& components = floating.begin()->second;
      std::vector<std::string> located;
      for (const auto& c : components) located.push_back(sys_.located(c));
      throw InputError("missing electrical ground: the circuit of " + name_list(located) +
                           " has no reference potential (connect a Ground to it)",
                       sys_.instance_where[components.front()], components.front());
    }
  }

  const Library& library_;
  FlatSystem& sys_;
  ComponentType root_type_;
  InstanceDecl root_instance_;
  std::vector<std::unique_ptr<ParameterScope>> scopes_;
  std::set<std::string> instances_;
  std::vector<Endpoint> endpoints_;
  std::vector<bool> connected_;
  UnionFind sets_;
  std::unordered_map<std::string, int> outside_, inside_;
  std::map<int, std::pair<std::string, SourceLoc>> net_where_;
  std::unordered_map<const EquationDecl*, EquationAst> parsed_;
};

}  // namespace

FlatSystem flatten(const Netlist& netlist, const Library& library) {
  FlatSystem sys;
  sys.model_name = netlist.name;
  sys.settings = netlist.settings;
  Flattener(library, sys).run(netlist);
  return sys;
}

void set_parameter(Netlist& netlist, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  const std::size_t dot = assignment.rfind('.', eq);
  if (eq == std::string::npos || dot == std::string::npos || dot == 0)
    throw InputError("--set needs instance.parameter=value, not '" + assignment + "'");
  const std::string inst = assignment.substr(0, dot);
  const std::string param = assignment.substr(dot + 1, eq - dot - 1);
  std::string text = assignment.substr(eq + 1);
  for (InstanceDecl& decl : netlist.components) {
    if (decl.name != inst) continue;
    WrittenValue value;
    value.where = SourceLoc{"--set " + assignment, 0, 0};
    value.base_dir = ".";
    char* end = nullptr;
    const double number = std::strtod(text.c_str(), &end);
    if (!text.empty() && end && *end == '\0') value.value = number;
    else if (text == "true" || text == "false") value.value = text == "true";
    else value.value = text;
    decl.parameters[param] = value;
    return;
  }
  throw InputError("--set: no component '" + inst + "' in " + netlist.file);
}

}  // namespace lever
