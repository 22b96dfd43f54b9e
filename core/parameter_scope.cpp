#include "core/parameter_scope.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/lower.hpp"
#include "core/number_text.hpp"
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
                               const ParameterScope* parent, ExprPool& pool)
    : type_(type), instance_(instance), path_(path), parent_(parent), pool_(pool) {}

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

double ParameterScope::number(const std::string& name, const SourceLoc& used_at) const {
  if (auto it = numbers_.find(name); it != numbers_.end()) return it->second;
  const ParameterDecl* decl = type_.find_parameter(name);
  if (decl->is_string) throw InputError("parameter '" + name + "' is text, not a number", used_at, path_);
  if (evaluating_[name]) throw InputError("parameter '" + name + "' depends on itself", used_at, path_);
  evaluating_[name] = true;
  const ParameterScope* scope = nullptr;
  const WrittenValue& value = written(name, &scope);
  double result = scope->evaluate(value, decl->unit, name, path_);
  evaluating_[name] = false;
  // A mass of -1 kg or an SOC0 of 1.5: bad input, at the value as written.
  if (const std::string why = bounds_violation(result, bounds(decl->range, decl->unit, "min/max of " + name), false);
      !why.empty())
    throw InputError("parameter '" + name + "' = " + number_text(result) + " " + why + " (" + type_.name + ")",
                     value.where, path_);
  numbers_[name] = result;
  return result;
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
  const double result = evaluate_written(value, unit, what, owner);
  // inf, nan, 1/0 or an overflowing product: a value no equation can use, refused where written.
  if (!std::isfinite(result)) {
    const std::string written_text = std::holds_alternative<std::string>(value.value)
                                         ? " (" + std::get<std::string>(value.value) + ")"
                                         : std::string();
    throw InputError("the value of '" + what + "'" + written_text + " is " + number_text(result) +
                         ", not a finite number",
                     value.where, owner.empty() ? path_ : owner);
  }
  return result;
}

double ParameterScope::evaluate_written(const WrittenValue& value, const std::string& unit, const std::string& what,
                                        const std::string& owner) const {
  if (const double* d = std::get_if<double>(&value.value)) return *d;
  if (const bool* b = std::get_if<bool>(&value.value)) return *b ? 1.0 : 0.0;
  const std::string& text = std::get<std::string>(value.value);
  try {
    if (looks_like_quantity(text) || written_as_quantity(text)) return convert_quantity(text, parse_unit(unit), what);
    Ast ast = parse_expression(text);
    LowerContext ctx;
    ctx.resolve_name = [&](const std::string& name, int column) -> ExprId {
      if (has(name)) return pool_.constant(number(name, value.where));
      throw InputError("unknown parameter '" + name + "' in the value of '" + what + "'",
                       SourceLoc{"", 0, column});
    };
    ExprId e = lower(ast, pool_, ctx);
    if (!pool_.is_constant(e)) throw InputError("the value of '" + what + "' is not a constant", SourceLoc{});
    return pool_.node(e).value;
  } catch (const InputError& e) {
    SourceLoc where = value.where;
    if (e.where().column > 0 && where.column > 0) where.column += e.where().column;  // past the opening quote
    throw InputError(e.what(), where, owner.empty() ? path_ : owner);
  }
}

Bounds ParameterScope::bounds(const ValueRange& range, const std::string& unit, const std::string& what) const {
  Bounds b;
  if (range.min) {
    b.min = evaluate(*range.min, unit, what);
    b.min_where = range.min->where;
  }
  if (range.max) {
    b.max = evaluate(*range.max, unit, what);
    b.max_where = range.max->where;
  }
  return b;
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
