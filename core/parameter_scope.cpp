#include "core/parameter_scope.hpp"

#include <cctype>
#include <filesystem>

#include "core/lower.hpp"
#include "core/parser.hpp"
#include "core/units.hpp"

namespace lever {
namespace {

// "0.1 kgg": a number, a space, then a word. Meant as a quantity, so a bad unit should be
// reported as such rather than as an unknown name in an expression.
bool written_as_quantity(const std::string& text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  if (i >= text.size() || !(std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) return false;
  while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) {
    if (!(std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.' || text[i] == 'e' || text[i] == 'E' ||
          text[i] == '-' || text[i] == '+'))
      return false;
    ++i;
  }
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]));
}

}  // namespace

ParameterScope::ParameterScope(const ComponentType& type, const InstanceDecl& instance, const std::string& path,
                               const ParameterScope* parent, ExprPool& pool, FlatSystem* system)
    : type_(type), instance_(instance), path_(path), parent_(parent), pool_(pool), system_(system) {}

const WrittenValue& ParameterScope::written(const std::string& name, const ParameterScope** scope) const {
  if (auto it = instance_.parameters.find(name); it != instance_.parameters.end()) {
    *scope = parent_;
    return it->second;
  }
  const ParameterDecl* decl = type_.find_parameter(name);
  if (!decl->default_value)
    throw InputError("parameter '" + name + "' of " + type_.name + " has no default and must be set",
                     instance_.where, path_);
  *scope = this;
  return *decl->default_value;
}

ExprId ParameterScope::node(const std::string& name, const SourceLoc& used_at) const {
  if (auto it = nodes_.find(name); it != nodes_.end()) return it->second;
  const ParameterDecl* decl = type_.find_parameter(name);
  if (decl->is_string) throw InputError("parameter '" + name + "' is text, not a number", used_at, path_);
  if (evaluating_[name]) throw InputError("parameter '" + name + "' depends on itself", used_at, path_);
  evaluating_[name] = true;
  const ParameterScope* scope = nullptr;
  const WrittenValue& value = written(name, &scope);
  ExprId result = scope->value_node(value, decl->unit, name, path_);
  if (system_) result = system_->declare_parameter(path_ + "." + name, decl->unit, decl->doc, value.where, result);
  evaluating_[name] = false;
  nodes_[name] = result;
  return result;
}

double ParameterScope::number(const std::string& name, const SourceLoc& used_at, const std::string& reason) const {
  const ExprId e = node(name, used_at);
  if (!system_) return pool_.node(e).value;
  system_->mark_structural(e, reason.empty() ? "read as a number when the model is built" : reason);
  return system_->parameter_value(e);
}

std::string ParameterScope::text(const std::string& name, const SourceLoc& used_at, std::string* base_dir) const {
  const ParameterDecl* decl = type_.find_parameter(name);
  if (!decl || !decl->is_string) throw InputError("'" + name + "' is not a text parameter", used_at, path_);
  const ParameterScope* scope = nullptr;
  const WrittenValue& value = written(name, &scope);
  if (!std::holds_alternative<std::string>(value.value))
    throw InputError("parameter '" + name + "' must be text", value.where, path_);
  if (base_dir) *base_dir = value.base_dir;
  const std::string& written_text = std::get<std::string>(value.value);
  // Passed down by a composite type (file = "${file}"): the ${} refer to the composite's parameters.
  if (scope != this && scope && written_text.find("${") != std::string::npos)
    return scope->expand(written_text, value.where, base_dir);
  return written_text;
}

double ParameterScope::evaluate(const WrittenValue& value, const std::string& unit, const std::string& what,
                                const std::string& owner) const {
  const ExprId e = value_node(value, unit, what, owner);
  if (!system_) return pool_.node(e).value;
  const std::string& instance = owner.empty() ? path_ : owner;
  system_->mark_structural(e, "sets the start value of " + (instance.empty() ? what : instance + "." + what));
  return system_->parameter_value(e);
}

ExprId ParameterScope::value_node(const WrittenValue& value, const std::string& unit, const std::string& what,
                                  const std::string& owner) const {
  if (const double* d = std::get_if<double>(&value.value)) return pool_.constant(*d);
  if (const bool* b = std::get_if<bool>(&value.value)) return pool_.constant(*b ? 1.0 : 0.0);
  const std::string& text = std::get<std::string>(value.value);
  try {
    if (looks_like_quantity(text) || written_as_quantity(text))
      return pool_.constant(convert_quantity(text, parse_unit(unit), what));
    Ast ast = parse_expression(text);
    LowerContext ctx;
    ctx.resolve_name = [&](const std::string& name, int column) -> ExprId {
      if (has(name)) return node(name, value.where);
      throw InputError("unknown parameter '" + name + "' in the value of '" + what + "'",
                       SourceLoc{"", 0, column});
    };
    ExprId e = lower(ast, pool_, ctx);
    // Only parameters (and constants) may appear: no time, no variables, no der() or pre().
    bool constant = !pool_.depends_on_time(e);
    for (VarId v : pool_.variables(e))
      if (!system_ || !system_->is_parameter(v)) constant = false;
    if (!constant) throw InputError("the value of '" + what + "' is not a constant", SourceLoc{});
    return e;
  } catch (const InputError& e) {
    SourceLoc where = value.where;
    if (e.where().column > 0 && where.column > 0) where.column += e.where().column;  // past the opening quote
    throw InputError(e.what(), where, owner.empty() ? path_ : owner);
  }
}

std::string ParameterScope::expand(const std::string& text, const SourceLoc& where, std::string* base_dir) const {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t open = text.find("${", pos);
    if (open == std::string::npos) {
      out += text.substr(pos);
      break;
    }
    std::size_t close = text.find('}', open);
    if (close == std::string::npos) throw InputError("unclosed ${ in '" + text + "'", where, path_);
    out += text.substr(pos, open - pos);
    out += this->text(text.substr(open + 2, close - open - 2), where, base_dir);
    pos = close + 1;
  }
  return out;
}

}  // namespace lever
