#include "core/flat_system.hpp"

namespace lever {

VarId FlatSystem::add_variable(FlatVariable v) {
  const VarId id = static_cast<VarId>(variables.size());
  by_name.emplace(v.name, id);
  variables.push_back(std::move(v));
  return id;
}

VarId FlatSystem::derivative(VarId x) {
  if (variables[x].derivative != kNoVar) return variables[x].derivative;
  FlatVariable d;
  d.name = "der(" + variables[x].name + ")";
  d.component = variables[x].component;
  d.derivative_of = x;
  const VarId id = add_variable(std::move(d));
  variables[x].derivative = id;
  return id;
}

VarId FlatSystem::pre(VarId x) {
  if (variables[x].pre != kNoVar) return variables[x].pre;
  FlatVariable p;
  p.name = "$pre(" + variables[x].name + ")";
  p.component = variables[x].component;
  p.pre_of = x;
  p.discrete = true;
  p.input = true;
  const VarId id = add_variable(std::move(p));
  variables[x].pre = id;
  return id;
}

VarId FlatSystem::initial_flag() {
  if (initial != kNoVar) return initial;
  FlatVariable flag;
  flag.name = "$initial";
  flag.discrete = true;
  flag.input = true;
  initial = add_variable(std::move(flag));
  return initial;
}

ExprId FlatSystem::declare_parameter(const std::string& name, const std::string& unit, const std::string& doc,
                                     const SourceLoc& where, ExprId value) {
  FlatParameter p;
  p.name = name;
  p.unit = unit;
  p.doc = doc;
  p.where = where;
  p.value = parameter_value(value);
  ExprId stands_for = value;
  if (pool.is_constant(value)) {
    FlatVariable v;
    v.name = name;
    v.component = name.substr(0, name.rfind('.'));
    v.unit = unit;
    v.start = p.value;
    v.input = true;
    v.parameter = static_cast<int>(parameters.size());
    p.var = add_variable(std::move(v));
    stands_for = pool.variable(p.var);
  } else {
    p.derived = true;
  }
  p.value_expr = stands_for;
  parameters.push_back(std::move(p));
  return stands_for;
}

double FlatSystem::parameter_value(ExprId e) const {
  if (pool.is_constant(e)) return pool.node(e).value;
  // A coefficient may read a table at a parameter's value (table1(map, k)).
  const TableEval table = [&](std::uint32_t t, int order, double x) { return tables[t]->evaluate(x, order); };
  const Table2Eval table2 = [&](std::uint32_t t, int partial, double u1, double u2) {
    return tables2[t]->evaluate(u1, u2, partial);
  };
  return pool.evaluate(e, [&](VarId v) { return variables[v].start; }, 0.0, table, table2);
}

void FlatSystem::mark_structural(ExprId e, const std::string& reason) {
  for (VarId v : pool.variables(e)) {
    if (!is_parameter(v)) continue;
    FlatParameter& p = parameters[variables[v].parameter];
    if (!p.tunable) continue;
    p.tunable = false;
    p.structural_reason = reason;
  }
}

ExprId FlatSystem::derivative_expression(VarId x) {
  return is_parameter(x) ? pool.zero() : pool.variable(derivative(x));
}

std::string FlatSystem::located(const std::string& instance) const {
  auto it = instance_where.find(instance);
  if (it == instance_where.end() || it->second.file.empty()) return instance;
  return instance + " (" + it->second.file + ":" + std::to_string(it->second.line) + ")";
}

std::vector<const Table1D*> FlatSystem::table_pointers() const {
  std::vector<const Table1D*> out;
  out.reserve(tables.size());
  for (const auto& t : tables) out.push_back(t.get());
  return out;
}

std::vector<const Table2D*> FlatSystem::table2_pointers() const {
  std::vector<const Table2D*> out;
  out.reserve(tables2.size());
  for (const auto& t : tables2) out.push_back(t.get());
  return out;
}

}  // namespace lever
