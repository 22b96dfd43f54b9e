#include "apps/lever/drive_modes.hpp"

#include <algorithm>

#include "core/netlist_variant.hpp"
#include "core/toml_reader.hpp"

namespace lever::cli {
namespace {

// `component` is `instance` or lies inside it ("c2.friction" inside "c2").
bool inside(const std::string& component, const std::string& instance) {
  return component == instance || (component.size() > instance.size() && component.compare(0, instance.size(), instance) == 0 &&
                                   component[instance.size()] == '.');
}

bool names_an_instance(const Model& model, const std::string& instance) {
  const auto& vars = model.system.variables;
  return std::any_of(vars.begin(), vars.end(), [&](const FlatVariable& v) { return inside(v.component, instance); });
}

DriveMode read_mode(const SectionEntry& entry, const Model& model) {
  const std::string what = "mode '" + entry.key + "'";
  const toml::table* t = entry.value->as_table();
  if (!t) throw InputError(what + " must be a table { value = ..., locked = [...], doc = \"...\" }", entry.where);
  expect_keys(*t, entry.file, what, {"value", "locked", "doc"});
  DriveMode mode;
  mode.name = entry.key;
  mode.where = entry.where;
  const toml::node* value = t->get("value");
  if (!value || !value->is_number()) throw InputError(what + " needs value, the mode signal's value in it", entry.where);
  mode.value = value->value<double>().value_or(0.0);
  if (const toml::node* doc = t->get("doc")) mode.doc = read_string(*doc, entry.file, what + ": doc");
  if (const toml::node* locked = t->get("locked")) {
    const toml::array* names = locked->as_array();
    if (!names) throw InputError(what + ": locked must be an array of instance names", location(*locked, entry.file));
    for (const toml::node& n : *names) {
      const std::string name = read_string(n, entry.file, what + ": locked");
      if (!names_an_instance(model, name))
        throw InputError(what + ": locked names '" + name + "', which is not an instance of the netlist", location(n, entry.file));
      mode.locked.push_back(name);
    }
  }
  return mode;
}

}  // namespace

const DriveMode* DriveModes::find(const std::string& name) const {
  for (const DriveMode& m : modes)
    if (m.name == name) return &m;
  return nullptr;
}

DriveModes read_drive_modes(const std::string& netlist_path, const Model& model) {
  DriveModes out;
  for (const SectionEntry& entry : inherited_section(netlist_path, "modes")) {
    if (entry.key == "signal") {
      out.signal = read_string(*entry.value, entry.file, "[modes] signal");
      try {
        model.signals(out.signal);
      } catch (const InputError&) {
        throw InputError("[modes] signal '" + out.signal + "' is not a variable of the netlist", location(*entry.value, entry.file));
      }
      continue;
    }
    out.modes.push_back(read_mode(entry, model));
  }
  return out;
}

bool constraint_acts_in(const std::string& component, const DriveMode& mode, const DriveModes& all) {
  const auto locked_in = [&](const DriveMode& m) {
    return std::any_of(m.locked.begin(), m.locked.end(), [&](const std::string& i) { return inside(component, i); });
  };
  const bool switched = std::any_of(all.modes.begin(), all.modes.end(), locked_in);
  return !switched || locked_in(mode);
}

}  // namespace lever::cli
