#include "core/provenance.hpp"

#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>

#include "core/json_text.hpp"
#include "lever_version.hpp"

namespace lever {

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    hash ^= static_cast<unsigned char>(*it);
    hash *= 0x100000001b3ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string with_provenance(const std::string& json, const Provenance& p) {
  const std::size_t open = json.find('{');
  if (open == std::string::npos) return json;
  char created[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &utc);
  std::string overrides = "[";
  for (std::size_t k = 0; k < p.overrides.size(); ++k) overrides += (k ? ", " : "") + json_string(p.overrides[k]);
  overrides += "]";
  std::string inputs = "[";
  for (std::size_t k = 0; k < p.inputs.size(); ++k)
    inputs += std::string(k ? ", " : "") + "{\"" + p.inputs[k].first + "\": " + json_string(p.inputs[k].second) + "}";
  inputs += "]";
  std::string fields = "\n  \"schema\": " + json_string(p.schema) + ",\n  \"lever_version\": " + json_string(LEVER_VERSION) +
                       ",\n  \"created\": " + json_string(created) + ",\n  \"netlist\": {\"path\": " +
                       json_string(p.netlist) + ", \"fnv1a64\": " + json_string(file_hash(p.netlist)) +
                       "},\n  \"overrides\": " + overrides + ",\n  \"inputs\": " + inputs;
  // The object may have been empty ("{\n}"): then no comma after the fields.
  std::size_t next = open + 1;
  while (next < json.size() && (json[next] == '\n' || json[next] == ' ')) ++next;
  const bool empty = next < json.size() && json[next] == '}';
  return json.substr(0, open + 1) + fields + (empty ? "\n" : ",") + json.substr(open + 1);
}

}  // namespace lever
