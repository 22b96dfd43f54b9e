// Parameter values of one instance, evaluated on demand in dependency order.
//
// A parameter's value comes from the instance's override (evaluated in the parent's scope, since
// it was written there) or from the type's default (evaluated in this scope). A written value is a
// number (SI), a quantity with a unit ("0.1 kg*m^2"), or an expression over other parameters ("2*R").
// With a flat system to declare them in, parameters stay symbolic (FlatSystem::declare_parameter)
// and a value read as a number makes the parameters it reads structural; without one (tools
// that only want numbers) every value is folded to a constant.
#pragma once
#include <map>
#include <string>

#include "core/declarations.hpp"
#include "core/expr.hpp"
#include "core/flat_system.hpp"

namespace lever {

class ParameterScope {
 public:
  ParameterScope(const ComponentType& type, const InstanceDecl& instance, const std::string& path,
                 const ParameterScope* parent, ExprPool& pool, FlatSystem* system = nullptr);

  bool has(const std::string& name) const { return type_.find_parameter(name) != nullptr; }
  // The expression standing for a numeric parameter in equations (its variable, or for a
  // derived parameter an expression over other parameters' variables).
  ExprId node(const std::string& name, const SourceLoc& used_at) const;
  // Its value as a number; `reason` (when parameters are symbolic) says why the structure needs it.
  double number(const std::string& name, const SourceLoc& used_at, const std::string& reason = "") const;
  // A text parameter; base_dir (if given) receives the directory of the file it was written in.
  std::string text(const std::string& name, const SourceLoc& used_at, std::string* base_dir = nullptr) const;
  // Value of a written number/quantity/expression, in this scope, converted for `unit`.
  // owner: the instance the value is for (messages name it); default this scope's. The parameters
  // it reads become structural (the value is used as a number: a start value).
  double evaluate(const WrittenValue& value, const std::string& unit, const std::string& what,
                  const std::string& owner = "") const;
  // The same as an expression over parameters (constant without a flat system).
  ExprId value_node(const WrittenValue& value, const std::string& unit, const std::string& what,
                    const std::string& owner = "") const;
  // Expands ${param} references to text parameters; base_dir as for text() (last one expanded).
  std::string expand(const std::string& text, const SourceLoc& where, std::string* base_dir = nullptr) const;
  const std::string& path() const { return path_; }

 private:
  const WrittenValue& written(const std::string& name, const ParameterScope** scope) const;

  const ComponentType& type_;
  const InstanceDecl& instance_;
  std::string path_;
  const ParameterScope* parent_;
  ExprPool& pool_;
  FlatSystem* system_;
  mutable std::map<std::string, ExprId> nodes_;
  mutable std::map<std::string, bool> evaluating_;  // cycle detection
};

}  // namespace lever
