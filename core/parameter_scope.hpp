// Parameter values of one instance, evaluated on demand in dependency order.
//
// A parameter's value comes from the instance's override (evaluated in the parent's scope, since
// it was written there) or from the type's default (evaluated in this scope). A written value is a
// number (SI), a quantity with a unit ("0.1 kg*m^2"), or an expression over other parameters ("2*R").
#pragma once
#include <map>
#include <string>

#include "core/declarations.hpp"
#include "core/expr.hpp"
#include "core/value_range.hpp"

namespace lever {

class ParameterScope {
 public:
  ParameterScope(const ComponentType& type, const InstanceDecl& instance, const std::string& path,
                 const ParameterScope* parent, ExprPool& pool);

  bool has(const std::string& name) const { return type_.find_parameter(name) != nullptr; }
  double number(const std::string& name, const SourceLoc& used_at) const;
  // A text parameter; base_dir (if given) receives the directory of the file it was written in.
  std::string text(const std::string& name, const SourceLoc& used_at, std::string* base_dir = nullptr) const;
  // Value of a written number/quantity/expression, in this scope, converted for `unit`.
  // owner: the instance the value is for (messages name it); default this scope's.
  double evaluate(const WrittenValue& value, const std::string& unit, const std::string& what,
                  const std::string& owner = "") const;
  // min and max evaluated in this scope (where the type declares them); -inf/+inf where absent.
  Bounds bounds(const ValueRange& range, const std::string& unit, const std::string& what) const;
  // Expands ${param} references to text parameters; base_dir as for text() (last one expanded).
  std::string expand(const std::string& text, const SourceLoc& where, std::string* base_dir = nullptr) const;
  const std::string& path() const { return path_; }

 private:
  // evaluate() without its check that the result is finite.
  double evaluate_written(const WrittenValue& value, const std::string& unit, const std::string& what,
                          const std::string& owner) const;
  const WrittenValue& written(const std::string& name, const ParameterScope** scope) const;

  const ComponentType& type_;
  const InstanceDecl& instance_;
  std::string path_;
  const ParameterScope* parent_;
  ExprPool& pool_;
  mutable std::map<std::string, double> numbers_;
  mutable std::map<std::string, bool> evaluating_;  // cycle detection
};

}  // namespace lever
