#include "core/netlist_variant.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "core/library.hpp"
#include "core/name_list.hpp"
#include "core/netlist.hpp"
#include "core/summary.hpp"
#include "core/toml_reader.hpp"

namespace lever {
namespace {

namespace fs = std::filesystem;

const toml::table* model_table(const toml::table& root) {
  const toml::node* m = root.get("model");
  return m ? m->as_table() : nullptr;
}

std::string canonical(const std::string& path) {
  std::error_code ignored;
  return fs::weakly_canonical(path, ignored).string();
}

// The strings of `[model] KEY = [...]`, each with where it was written.
std::vector<std::pair<std::string, SourceLoc>> read_name_list(const toml::table& model, const char* key,
                                                              const std::string& file) {
  std::vector<std::pair<std::string, SourceLoc>> out;
  const toml::node* node = model.get(key);
  if (!node) return out;
  const toml::array* names = node->as_array();
  if (!names) throw InputError(std::string(key) + " must be an array of names", location(*node, file));
  for (const toml::node& n : *names) out.emplace_back(read_string(n, file, "a name in " + std::string(key)), location(n, file));
  return out;
}

bool names_instance(const std::string& path, const std::string& instance) {
  return path.size() > instance.size() && path.compare(0, instance.size(), instance) == 0 && path[instance.size()] == '.';
}

// Whether an expression (equation language) names a variable of `instance` ("mga.P_dc", "mga").
bool expression_names(const std::string& text, const std::string& instance) {
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  for (std::size_t i = 0; i < text.size();) {
    if (!word(text[i])) { ++i; continue; }
    std::size_t end = i;
    while (end < text.size() && word(text[end])) ++end;
    const std::string token = text.substr(i, end - i);
    if (token == instance || names_instance(token, instance)) return true;
    i = end;
  }
  return false;
}

InstanceDecl* find_instance(Netlist& net, const std::string& name) {
  for (InstanceDecl& inst : net.components)
    if (inst.name == name) return &inst;
  return nullptr;
}

// Drops the instances and every connection end naming them; a net left with fewer than two ends goes too.
void remove_instances(const std::vector<std::pair<std::string, SourceLoc>>& names, const BaseRef& base, Netlist& net,
                      VariantEdit& edit) {
  for (const auto& entry : names) {
    // Not a structured binding: clang before 16 cannot capture one in the lambda below.
    const std::string& name = entry.first;
    const SourceLoc& where = entry.second;
    if (std::find(edit.removed.begin(), edit.removed.end(), name) != edit.removed.end())
      throw InputError("remove lists '" + name + "' twice", where, name);
    auto it = std::find_if(net.components.begin(), net.components.end(), [&](const InstanceDecl& i) { return i.name == name; });
    if (it == net.components.end())
      throw InputError("remove: the base netlist " + base.written + " has no instance '" + name + "'", where, name);
    net.components.erase(it);
    edit.removed.push_back(name);
  }
  const auto removed = [&](const PortRefDecl& end) {
    return std::any_of(edit.removed.begin(), edit.removed.end(), [&](const std::string& r) { return names_instance(end.path, r); });
  };
  for (auto c = net.connections.begin(); c != net.connections.end();) {
    std::vector<std::string> gone;
    for (const PortRefDecl& end : c->ends)
      if (removed(end)) gone.push_back(end.path.substr(0, end.path.find('.')));
    if (gone.empty()) { ++c; continue; }
    c->ends.erase(std::remove_if(c->ends.begin(), c->ends.end(), removed), c->ends.end());
    for (const PortRefDecl& end : c->ends) {
      std::vector<std::string>& lost = edit.cut_off[end.path.substr(0, end.path.find('.'))];
      for (const std::string& g : gone)
        if (std::find(lost.begin(), lost.end(), g) == lost.end()) lost.push_back(g);
    }
    if (c->ends.size() >= 2) { ++c; continue; }
    edit.dropped_nets.push_back(c->name.empty() ? "(unnamed, " + c->where.file + ":" + std::to_string(c->where.line) + ")" : c->name);
    c = net.connections.erase(c);
  }
}

// An instance written without `type`: its keys override the base instance's, one by one.
void merge_instance(const std::string& name, const toml::table& written, const std::string& file, const SourceLoc& where,
                    InstanceDecl& into) {
  toml::table typed = written;
  typed.insert_or_assign("type", into.type);  // read as an instance of the base's type
  InstanceDecl edit = read_instance(name, typed, file, where);
  for (auto& [key, value] : edit.parameters) into.parameters[key] = value;
  for (auto& [key, table] : edit.tables) into.tables[key] = table;
  for (auto& [key, start] : edit.starts) {
    StartOverride& s = into.starts[key];
    if (start.start) s.start = start.start;
    if (start.fixed) s.fixed = start.fixed;
    s.where = start.where;
  }
}

void edit_components(const toml::node& node, const std::string& file, const BaseRef& base, Netlist& net, VariantEdit& edit) {
  const toml::table* t = node.as_table();
  if (!t) throw InputError("[components] must be a table of instances", location(node, file));
  for (auto&& [key, value] : *t) {
    const std::string name(key.str());
    const SourceLoc where = location(key, file);
    const toml::table* written = value.as_table();
    if (!written) throw InputError("component '" + name + "' must be a table", where, name);
    if (std::find(edit.removed.begin(), edit.removed.end(), name) != edit.removed.end())
      throw InputError("component '" + name + "' is both removed (in [model] remove) and written here", where, name);
    InstanceDecl* existing = find_instance(net, name);
    if (written->contains("type")) {
      InstanceDecl replacement = read_instance(name, *written, file, where);
      if (existing) {
        *existing = std::move(replacement);
        edit.replaced.push_back(name);
      } else {
        net.components.push_back(std::move(replacement));
        edit.added.push_back(name);
      }
    } else if (existing) {
      merge_instance(name, *written, file, where, *existing);
      edit.changed.push_back(name);
    } else {
      throw InputError("component '" + name + "' has no type and the base netlist " + base.written +
                           " has no instance of that name: give a type to add one",
                       where, name);
    }
  }
}

// A named net replaces the base's net of that name; other nets are added.
void edit_connections(const toml::node& node, const std::string& file, Netlist& net) {
  for (ConnectionDecl& c : read_connections(node, file)) {
    auto same = std::find_if(net.connections.begin(), net.connections.end(),
                             [&](const ConnectionDecl& b) { return !c.name.empty() && b.name == c.name; });
    if (same != net.connections.end()) *same = std::move(c);
    else net.connections.push_back(std::move(c));
  }
}

void edit_summary(const toml::table& model, const toml::table& root, const std::string& file, const BaseRef& base,
                  Netlist& net, VariantEdit& edit) {
  const auto find = [&](const std::string& name) {
    return std::find_if(net.summary.begin(), net.summary.end(), [&](const SummaryDecl& s) { return s.name == name; });
  };
  for (const auto& [name, where] : read_name_list(model, "remove_summary", file)) {
    auto it = find(name);
    if (it == net.summary.end())
      throw InputError("remove_summary: the base netlist " + base.written + " has no summary entry '" + name + "'", where);
    net.summary.erase(it);
  }
  std::set<std::string> written_here;
  if (const toml::node* s = root.get("summary")) {
    for (SummaryDecl& entry : read_summary(*s, file)) {
      written_here.insert(entry.name);
      auto it = find(entry.name);
      if (it != net.summary.end()) *it = std::move(entry);
      else net.summary.push_back(std::move(entry));
    }
  }
  // The base's entries over a removed instance could only fail; `lever check` lists them.
  std::erase_if(net.summary, [&](const SummaryDecl& s) {
    if (written_here.count(s.name)) return false;
    for (const std::string& r : edit.removed)
      if (expression_names(s.expression, r)) {
        edit.dropped_summary.push_back(s.name);
        return true;
      }
    return false;
  });
}

// Whether any text in a TOML value (a string, or strings in arrays and tables) names `instance`.
bool value_names(const toml::node& node, const std::string& instance) {
  if (const auto* s = node.as_string()) return expression_names(s->get(), instance);
  if (const toml::array* a = node.as_array())
    return std::any_of(a->begin(), a->end(), [&](const toml::node& n) { return value_names(n, instance); });
  if (const toml::table* t = node.as_table())
    return std::any_of(t->begin(), t->end(), [&](const auto& kv) { return value_names(kv.second, instance); });
  return false;
}

std::vector<SectionEntry> inherited_entries(const std::string& path, const std::string& section,
                                            std::vector<std::string>& open_files, std::vector<std::string>* dropped,
                                            SameKey same_key) {
  auto document = std::make_shared<const toml::table>(parse_toml_file(path));
  std::vector<SectionEntry> out;
  if (auto base = variant_base(*document, path, open_files)) {
    open_files.push_back(canonical(path));
    out = inherited_entries(base->path, section, open_files, dropped, same_key);
    open_files.pop_back();
    for (const auto& [name, where] : read_name_list(*model_table(*document), "remove", path))
      std::erase_if(out, [&, &name = name](const SectionEntry& e) {
        if (!value_names(*e.value, name)) return false;
        if (dropped) dropped->push_back(e.key);
        return true;
      });
  }
  const toml::node* node = document->get(section);
  if (!node) return out;
  const toml::table* table = node->as_table();
  if (!table) throw InputError("[" + section + "] must be a table", location(*node, path));
  std::vector<SectionEntry> own;
  for (auto&& [key, value] : *table) own.push_back({std::string(key.str()), &value, location(key, path), path, document});
  // toml++ keeps keys sorted by name; keep the order written.
  std::sort(own.begin(), own.end(), [](const SectionEntry& a, const SectionEntry& b) {
    return std::pair(a.where.line, a.where.column) < std::pair(b.where.line, b.where.column);
  });
  for (SectionEntry& e : own) {
    auto same = std::find_if(out.begin(), out.end(), [&](const SectionEntry& b) { return b.key == e.key; });
    if (same != out.end() && same_key == SameKey::replaces) *same = std::move(e);
    else out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

std::vector<SectionEntry> inherited_section(const std::string& netlist_path, const std::string& section,
                                            std::vector<std::string>* dropped, SameKey same_key) {
  std::vector<std::string> open_files;
  return inherited_entries(netlist_path, section, open_files, dropped, same_key);
}

std::optional<BaseRef> variant_base(const toml::table& root, const std::string& file,
                                    const std::vector<std::string>& open_files) {
  const toml::table* model = model_table(root);
  if (!model) return std::nullopt;
  const toml::node* node = model->get("base");
  if (!node) {
    for (const char* key : {"remove", "remove_summary"})
      if (const toml::node* edit = model->get(key))
        throw InputError(std::string(key) + " edits a base netlist: add base = \"NETLIST.toml\" to [model]", location(*edit, file));
    return std::nullopt;
  }
  BaseRef base;
  base.written = read_string(*node, file, "base");
  base.where = location(*node, file);
  fs::path p(base.written);
  if (p.is_relative() && directory_of(file) != ".") p = fs::path(directory_of(file)) / p;
  base.path = p.string();
  if (!fs::is_regular_file(p)) throw InputError("base netlist '" + base.written + "' not found (looked for " + base.path + ")", base.where);
  std::vector<std::string> reading = open_files;
  reading.push_back(canonical(file));
  const std::string target = canonical(base.path);
  if (auto it = std::find(reading.begin(), reading.end(), target); it != reading.end()) {
    std::vector<std::string> chain(it, reading.end());
    chain.push_back(target);
    std::string text;
    for (const std::string& c : chain) text += (text.empty() ? "" : " -> ") + fs::path(c).filename().string();
    throw InputError("the bases form a cycle: " + text, base.where);
  }
  return base;
}

void apply_variant(const toml::table& root, const std::string& file, const BaseRef& base, Netlist& net) {
  // [plots] is the CLI's, read through inherited_section, like this file's bases'.
  expect_keys(root, file, "the variant netlist", kNetlistSections);
  const toml::table& model = *model_table(root);
  expect_keys(model, file, "[model]", {"name", "doc", "library", "base", "remove", "remove_summary"});
  VariantEdit edit;
  edit.file = file;
  edit.base = base.written;
  if (const toml::node* r = model.get("remove")) edit.remove_where = location(*r, file);
  net.file = file;
  net.base_dir = directory_of(file);  // --cycle udds: cycles/ beside the variant
  net.name = model.get("name") ? read_string(*model.get("name"), file, "model name") : fs::path(file).stem().string();
  if (const toml::node* l = model.get("library")) {
    const toml::array* files = l->as_array();
    if (!files) throw InputError("library must be an array of library names or file names", location(*l, file));
    for (const toml::node& f : *files)
      net.library_files.push_back(library_location(read_string(f, file, "a library"), net.base_dir, location(f, file)));
  }
  remove_instances(read_name_list(model, "remove", file), base, net, edit);
  if (const toml::node* c = root.get("components")) edit_components(*c, file, base, net, edit);
  if (const toml::node* c = root.get("connections")) edit_connections(*c, file, net);
  edit_summary(model, root, file, base, net, edit);
  net.variant_of.insert(net.variant_of.begin(), std::move(edit));
}

InputError explain_variant_error(const InputError& error, const Netlist& net) {
  for (const VariantEdit& edit : net.variant_of) {
    auto it = edit.cut_off.find(error.component());
    if (it == edit.cut_off.end()) continue;
    std::string note = std::string(error.what()) + " (the variant " + edit.file;
    if (edit.remove_where.line > 0) note += ":" + std::to_string(edit.remove_where.line);
    note += " removed " + name_list(it->second) + ", which " + error.component() + " was connected to)";
    return InputError(note, error.where(), error.component());
  }
  return error;
}

std::vector<std::string> describe_variant(const Netlist& net) {
  std::vector<std::string> lines;
  for (const VariantEdit& edit : net.variant_of) {
    std::string line = "variant of " + edit.base + ": removed " + std::to_string(edit.removed.size()) + " instances";
    if (!edit.removed.empty()) line += " (" + name_list(edit.removed, 20) + ")";
    line += ", replaced " + std::to_string(edit.replaced.size());
    if (!edit.replaced.empty()) line += " (" + name_list(edit.replaced, 20) + ")";
    line += ", changed " + std::to_string(edit.changed.size());
    if (!edit.changed.empty()) line += " (" + name_list(edit.changed, 20) + ")";
    if (!edit.added.empty()) line += ", added " + std::to_string(edit.added.size()) + " (" + name_list(edit.added, 20) + ")";
    lines.push_back(line);
    if (!edit.dropped_nets.empty())
      lines.push_back("  nets dropped (fewer than two ends left): " + name_list(edit.dropped_nets, 20));
    if (!edit.dropped_summary.empty())
      lines.push_back("  summary entries dropped (they name a removed instance): " + name_list(edit.dropped_summary, 20));
  }
  return lines;
}

}  // namespace lever
