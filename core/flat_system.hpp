// The flattened model: scalar variables and residual equations, each with its provenance.
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/declarations.hpp"
#include "core/expr.hpp"
#include "core/table.hpp"
#include "core/table2d.hpp"
#include "core/value_range.hpp"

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
  bool input = false;            // set by the solver, not an unknown: pre(x), initial()
  Bounds bounds;                 // min and max as declared: leaving them stops a run
};

// assert(condition, "message"[, warning]) of a component (core/assert_statement.hpp).
struct FlatAssert {
  ExprId condition;
  std::string message;
  bool warning = false;
  std::string component;
  std::string text;
  SourceLoc where;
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
  std::vector<FlatAssert> asserts;
  std::vector<std::unique_ptr<Table1D>> tables;
  std::vector<std::string> table_names;
  std::vector<std::unique_ptr<Table2D>> tables2;  // read by table2(); numbered apart from tables
  std::vector<std::string> table2_names;
  std::vector<std::string> components;  // leaf instance paths
  std::unordered_map<std::string, SourceLoc> instance_where;  // every instance path -> its declaration
  std::unordered_map<std::string, VarId> by_name;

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
