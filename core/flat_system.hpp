// The flattened model: scalar variables and residual equations, each with its provenance.
#pragma once
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/declarations.hpp"
#include "core/expr.hpp"
#include "core/table.hpp"
#include "core/table2d.hpp"

namespace lever {

inline constexpr VarId kNoVar = std::numeric_limits<VarId>::max();

struct FlatVariable {
  std::string name;       // full path: "inertia1.w", "r.p.v", "der(inertia1.w)"
  std::string component;  // instance path that declares it
  std::string unit;
  double start = 0.0;
  bool fixed = false;        // start is an initial condition that must hold
  bool start_given = false;  // start was written (type or netlist), not the default 0
  VarId derivative = kNoVar;     // der(this), if it exists
  VarId derivative_of = kNoVar;  // for der(x): x  (no SourceLoc here: messages locate the component)
  bool discrete = false;         // piecewise constant: changes only at events
  bool prefer_state = false;     // index reduction keeps it a state if it can
  bool constraint = false;       // a constraint force (see inspect --constraints)
  std::string doc;               // kept for constraint forces only (messages and listings)
  VarId pre = kNoVar;            // pre(this), if used
  VarId pre_of = kNoVar;         // for pre(x): x
  bool input = false;            // set by the solver, not an unknown: pre(x), initial(), parameters
  int parameter = -1;            // a declared parameter's tape input: its index in FlatSystem::parameters
};

// A declared parameter of an instance. A free one (its value written as a number or a quantity)
// is a tape input, so a compiled model runs with a new value without being rebuilt; a derived one
// (written as an expression over other parameters, "2*R", or handed down by a composite, "m")
// follows the parameters it reads. A parameter the model's structure depends on (a start value,
// a branch chosen by its value, a zero that removes a term) is structural: its value is folded
// in as a constant, and changing it needs a rebuild (Modelica's Evaluate=true, MTK's tunable=false).
struct FlatParameter {
  std::string name;  // "battery.capacity"
  std::string unit;  // declared unit (coherent SI), "" = dimensionless
  std::string doc;
  SourceLoc where;   // where its value was written
  VarId var = kNoVar;  // free: its tape input
  ExprId value_expr = 0;  // derived: its value over other parameters' variables
  double value = 0.0;
  std::optional<double> min, max;  // declared range, if any
  bool derived = false;
  bool tunable = true;
  std::string structural_reason;  // why it is not tunable
};

enum class EquationOrigin { Component, Connection, UnconnectedPort };

struct FlatEquation {
  ExprId residual;        // residual = 0
  std::string component;  // instance path (or the net for connection equations)
  std::string text;       // as written, or a generated description
  SourceLoc where;
  EquationOrigin origin = EquationOrigin::Component;
  VarId lhs = kNoVar;     // the variable written alone on the left ("mode = ..."), if any
};

struct FlatSystem {
  std::string model_name;
  Settings settings;
  ExprPool pool;
  std::vector<FlatVariable> variables;
  std::vector<FlatEquation> equations;
  std::vector<std::unique_ptr<Table1D>> tables;
  std::vector<std::string> table_names;
  std::vector<std::unique_ptr<Table2D>> tables2;  // read by table2(); numbered apart from tables
  std::vector<std::string> table2_names;
  std::vector<std::string> components;  // leaf instance paths
  std::unordered_map<std::string, SourceLoc> instance_where;  // every instance path -> its declaration
  std::unordered_map<std::string, VarId> by_name;
  std::vector<FlatParameter> parameters;  // in the order flattening first reads them

  // A parameter of value `value` (an expression over parameter variables): a free parameter (a new
  // input variable) when value is a constant, otherwise a derived one. Returns the expression
  // that stands for it in equations.
  ExprId declare_parameter(const std::string& name, const std::string& unit, const std::string& doc,
                           const SourceLoc& where, ExprId value);
  // e evaluated at the parameters' values (e reads parameter variables only).
  double parameter_value(ExprId e) const;
  // Every free parameter e reads becomes structural, for `reason` (the first reason is kept).
  void mark_structural(ExprId e, const std::string& reason);
  bool is_parameter(VarId v) const { return variables[v].parameter >= 0; }
  // The expression for der(x): the derivative variable, or zero for a parameter.
  ExprId derivative_expression(VarId x);

  VarId add_variable(FlatVariable v);
  VarId find(const std::string& name) const {
    auto it = by_name.find(name);
    return it == by_name.end() ? kNoVar : it->second;
  }
  // The derivative variable der(x), created on first use.
  VarId derivative(VarId x);
  // The value of discrete x before the current event, pre(x), created on first use.
  VarId pre(VarId x);
  // initial(): 1 during the initial event iteration, 0 after; created on first use.
  VarId initial_flag();
  VarId initial = kNoVar;
  std::string describe(VarId v) const { return variables[v].name; }
  // "name (file:line)" for messages; the bare name when the instance is unknown.
  std::string located(const std::string& instance) const;
  std::vector<const Table1D*> table_pointers() const;
  std::vector<const Table2D*> table2_pointers() const;
};

}  // namespace lever
