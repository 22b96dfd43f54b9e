#include "apps/lever/summary_report.hpp"

#include "core/json_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace lever::cli {
void print_summary_table(std::ostream& out, const std::vector<SummaryEntry>& entries, const std::vector<double>& values) {
  std::size_t name_width = 0, value_width = 0, unit_width = 0;
  std::vector<std::string> texts;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", values[k]);
    texts.push_back(buffer);
    name_width = std::max(name_width, entries[k].name.size());
    value_width = std::max(value_width, texts.back().size());
    unit_width = std::max(unit_width, entries[k].unit.size());
  }
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const SummaryEntry& e = entries[k];
    std::string line = e.name + std::string(name_width - e.name.size() + 2, ' ');
    line += std::string(value_width - texts[k].size(), ' ') + texts[k] + " " + e.unit;
    if (!e.doc.empty()) line += std::string(unit_width - e.unit.size() + 2, ' ') + e.doc;
    while (line.back() == ' ') line.pop_back();  // no unit, no doc
    out << line << "\n";
  }
}

std::string summary_json(const std::string& model, double stop_time, const std::vector<SummaryEntry>& entries,
                         const std::vector<double>& values) {
  // Entries in netlist order; a dotted name opens (or continues) a nested object.
  struct Node {
    std::vector<std::pair<std::string, std::string>> fields;  // key, JSON text
    // held by pointer: a pair holding the struct being defined is an incomplete type to clang
    std::vector<std::pair<std::string, std::unique_ptr<Node>>> groups;
    Node& group(const std::string& key) {
      for (auto& [k, n] : groups)
        if (k == key) return *n;
      fields.emplace_back(key, "");  // marks the group's place among the fields
      return *groups.emplace_back(key, std::make_unique<Node>()).second;
    }
    std::string text(const std::string& indent) const {
      std::string out = "{";
      for (std::size_t k = 0; k < fields.size(); ++k) {
        const auto& [key, value] = fields[k];
        std::string body = value;
        if (body.empty())
          for (const auto& [g, n] : groups)
            if (g == key) body = n->text(indent + "  ");
        out += std::string(k ? "," : "") + "\n" + indent + "  " + json_string(key) + ": " + body;
      }
      return out + "\n" + indent + "}";
    }
  };
  Node root, units;
  root.fields.emplace_back("model", json_string(model));
  root.fields.emplace_back("stop_time", json_number(stop_time));
  for (std::size_t k = 0; k < entries.size(); ++k) {
    Node* at = &root;
    std::string name = entries[k].name;
    for (std::size_t dot; (dot = name.find('.')) != std::string::npos; name = name.substr(dot + 1))
      at = &at->group(name.substr(0, dot));
    at->fields.emplace_back(name, json_number(values[k]));
    units.fields.emplace_back(entries[k].name, json_string(entries[k].unit));
  }
  if (!entries.empty()) root.fields.emplace_back("units", units.text("  "));
  return root.text("") + "\n";
}

}  // namespace lever::cli
