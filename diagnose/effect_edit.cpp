#include "diagnose/effect_edit.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/library.hpp"
#include "diagnose/generated_value.hpp"

namespace lever::diagnose {
namespace {

std::string figure(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", value);
  std::string s = text;
  // TOML needs a float to look like one
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

void append_effect(EffectEdit& into, const EffectEdit& more) {
  into.removed.insert(into.removed.end(), more.removed.begin(), more.removed.end());
  into.added.insert(into.added.end(), more.added.begin(), more.added.end());
  into.nets.insert(into.nets.end(), more.nets.begin(), more.nets.end());
  into.changed.insert(into.changed.end(), more.changed.begin(), more.changed.end());
}

void apply_effect(const EffectEdit& edit, Netlist& netlist, const std::string& recording) {
  auto removed = [&](const std::string& end) {
    const std::string instance = end.substr(0, end.find('.'));
    return std::find(edit.removed.begin(), edit.removed.end(), instance) != edit.removed.end();
  };
  if (!edit.removed.empty()) {
    auto& c = netlist.components;
    c.erase(std::remove_if(c.begin(), c.end(),
                           [&](const InstanceDecl& i) {
                             return std::find(edit.removed.begin(), edit.removed.end(), i.name) != edit.removed.end();
                           }),
            c.end());
    for (ConnectionDecl& net : netlist.connections)
      net.ends.erase(std::remove_if(net.ends.begin(), net.ends.end(), [&](const PortRefDecl& e) { return removed(e.path); }),
                     net.ends.end());
    auto& n = netlist.connections;
    n.erase(std::remove_if(n.begin(), n.end(), [](const ConnectionDecl& net) { return net.ends.size() < 2; }), n.end());
  }
  const SourceLoc where{"lever diagnose", 0, 0};
  if (!edit.added.empty()) use_library(netlist, kEffectsLibrary);
  for (const AddedInstance& a : edit.added) {
    InstanceDecl instance;
    instance.name = a.name;
    instance.type = a.type;
    instance.type_where = instance.where = where;
    for (const auto& [name, value] : a.parameters) instance.parameters[name] = generated_value(value, "lever diagnose");
    for (const auto& [name, text] : a.texts) instance.parameters[name] = generated_value(text, "lever diagnose");
    netlist.components.push_back(std::move(instance));
  }
  // after the added instances: a value fitted per recording may be an added instance's
  for (const ParameterChange& p : edit.changed)
    for (InstanceDecl& instance : netlist.components)
      if (instance.name == p.instance && (p.recording.empty() || p.recording == recording))
        instance.parameters[p.parameter] = generated_value(p.value, "lever diagnose");
  for (const AddedNet& n : edit.nets) {
    ConnectionDecl net;
    net.name = n.name;
    net.where = where;
    for (const std::string& end : n.ends) net.ends.push_back(PortRefDecl{end, where});
    netlist.connections.push_back(std::move(net));
  }
}

std::string effect_variant_text(const EffectEdit& edit, const std::string& base_written,
                                const std::vector<std::string>& header) {
  std::ostringstream out;
  for (const std::string& line : header) out << "# " << line << "\n";
  for (const ParameterChange& p : edit.changed)
    if (!p.recording.empty())
      out << "# " << p.instance << "." << p.parameter << " = " << figure(p.value) << " while simulating " << p.recording
          << " only" << (p.comment.empty() ? "" : " (" + p.comment + ")") << "\n";
  out << "\n[model]\nbase = " << quoted(base_written) << "\n";
  if (!edit.added.empty()) out << "library = [" << quoted(kEffectsLibrary) << "]\n";
  if (!edit.removed.empty()) {
    out << "remove = [";
    for (std::size_t k = 0; k < edit.removed.size(); ++k) out << (k ? ", " : "") << quoted(edit.removed[k]);
    out << "]\n";
  }
  std::vector<std::string> instances;  // changed ones, each once, in order
  for (const ParameterChange& p : edit.changed)
    if (p.recording.empty() && std::find(instances.begin(), instances.end(), p.instance) == instances.end())
      instances.push_back(p.instance);
  for (const std::string& name : instances) {
    out << "\n[components." << name << "]\n";
    for (const ParameterChange& p : edit.changed) {
      if (p.instance != name || !p.recording.empty()) continue;
      out << p.parameter << " = " << figure(p.value);
      if (!p.comment.empty()) out << "   # " << p.comment;
      out << "\n";
    }
  }
  for (const AddedInstance& a : edit.added) {
    out << "\n";
    if (!a.comment.empty()) out << "# " << a.comment << "\n";
    out << "[components." << a.name << "]\ntype = " << quoted(a.type) << "\n";
    for (const auto& [name, value] : a.parameters) out << name << " = " << figure(value) << "\n";
    for (const auto& [name, text] : a.texts) out << name << " = " << quoted(text) << "\n";
  }
  if (!edit.nets.empty()) {
    out << "\n[connections]\n";
    for (const AddedNet& n : edit.nets) {
      out << n.name << " = [";
      for (std::size_t k = 0; k < n.ends.size(); ++k) out << (k ? ", " : "") << quoted(n.ends[k]);
      out << "]\n";
    }
  }
  return out.str();
}

}  // namespace lever::diagnose
