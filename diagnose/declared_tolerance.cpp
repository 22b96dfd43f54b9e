#include "diagnose/declared_tolerance.hpp"

#include <algorithm>

#include "core/netlist_variant.hpp"
#include "core/toml_reader.hpp"
#include "core/units.hpp"
#include "core/close_names.hpp"

namespace lever::diagnose {
namespace {

std::string with_close(const std::string& message, const std::string& name, const std::vector<std::string>& known) {
  const std::vector<std::string> close = close_names(name, known);
  return close.empty() ? message : message + "; close names: " + close.front();
}

// A channel's level: a quantity of the variable's kind ("2 C" would read as 275.15 K).
double level_of(const Model& model, const std::string& channel, const toml::node& value, const std::string& file,
                const SourceLoc& where) {
  const VarId v = model.system.find(channel);
  if (v == kNoVar) {
    std::vector<std::string> names;
    for (const auto& variable : model.system.variables) names.push_back(variable.name);
    throw InputError(with_close("[diagnose] level_tolerance: '" + channel + "' names no variable of the model", channel, names),
                     where);
  }
  const std::string text = read_string(value, file, "level_tolerance of " + channel);
  try {
    if (!text.empty() && text.back() == 'C' && parse_quantity(text).dim == parse_unit("K").dim)
      throw InputError("'" + text + "' is a temperature, not a difference: write it in K");
    return convert_quantity(text, parse_unit(model.system.variables[v].unit), "level_tolerance of " + channel);
  } catch (const InputError& e) {
    throw InputError(e.what(), where, channel);
  }
}

// A parameter's fraction: "40 %" or 0.4, of a parameter the instance's type has.
double fraction_of(const Model& model, const std::string& key, const toml::node& value, const std::string& file,
                   const SourceLoc& where) {
  const std::size_t dot = key.find('.');
  const std::string instance = key.substr(0, dot);
  const auto declared = std::find_if(model.netlist.components.begin(), model.netlist.components.end(),
                                     [&](const InstanceDecl& i) { return i.name == instance; });
  const ComponentType* type = declared == model.netlist.components.end() ? nullptr : model.library.find(declared->type);
  if (dot == std::string::npos || !type || !type->find_parameter(key.substr(dot + 1))) {
    std::vector<std::string> names;
    for (const InstanceDecl& i : model.netlist.components)
      if (const ComponentType* t = model.library.find(i.type))
        for (const ParameterDecl& p : t->parameters) names.push_back(i.name + "." + p.name);
    throw InputError(with_close("[diagnose] parameter_tolerance: '" + key + "' names no parameter of an instance", key, names),
                     where);
  }
  if (const auto number = value.value<double>()) return *number;
  const std::string text = read_string(value, file, "parameter_tolerance of " + key);
  try {
    const Quantity q = parse_quantity(text);
    if (!q.dim.dimensionless()) throw InputError("'" + text + "' is not a fraction: write it as \"40 %\" or 0.4");
    return q.value_si;
  } catch (const InputError& e) {
    throw InputError(e.what(), where, instance);
  }
}

}  // namespace

double DeclaredTolerances::fraction(const std::string& instance, const std::string& name, double otherwise) const {
  const auto it = parameter.find(instance + "." + name);
  return it == parameter.end() ? otherwise : std::max(it->second, otherwise);
}

DeclaredTolerances declared_tolerances(const std::string& netlist_path, const Model& model) {
  DeclaredTolerances out;
  // A variant's table follows its base's: each name it declares adds to or replaces the base's.
  for (const SectionEntry& entry : inherited_section(netlist_path, "diagnose", nullptr, SameKey::follows)) {
    const bool level = entry.key == "level_tolerance";
    if (!level && entry.key != "parameter_tolerance")
      throw InputError("[diagnose] has no setting '" + entry.key + "' (known: level_tolerance, parameter_tolerance)",
                       entry.where);
    const toml::table* table = entry.value->as_table();
    if (!table) throw InputError("[diagnose] " + entry.key + " must be a table of name = tolerance", entry.where);
    for (auto&& [key, value] : *table) {
      const std::string name(key.str());
      const SourceLoc where = location(key, entry.file);
      const double tolerance = level ? level_of(model, name, value, entry.file, where)
                                     : fraction_of(model, name, value, entry.file, where);
      if (!(tolerance > 0.0)) throw InputError(entry.key + " of " + name + " must be above 0", where, name);
      (level ? out.level : out.parameter)[name] = tolerance;
      out.where[name] = where;
    }
  }
  return out;
}

}  // namespace lever::diagnose
