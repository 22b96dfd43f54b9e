// What a JSON output says about the run that made it, so that a file found later can be traced
// to its inputs: lever's version, the netlist (path and a hash of its text), every override, the
// cycle or recordings, the date, and the schema of the file (docs/output-schemas.md).
#pragma once
#include <string>
#include <vector>

namespace lever {

struct Provenance {
  std::string schema;                  // "lever.summary/1", "lever.diagnosis/1"
  std::string netlist;                 // the path as given
  std::vector<std::string> overrides;  // --set inst.param=value, as given
  std::vector<std::pair<std::string, std::string>> inputs;  // ("cycle", "udds"), ("recording", "a.csv"), ...
};

// FNV-1a, 64 bits, of a file's bytes, as 16 hex digits ("" when it cannot be read).
std::string file_hash(const std::string& path);

// `json` (an object, as lever writes it: "{\n  ...") with the provenance fields first:
// "schema", "lever_version", "created" (UTC, ISO 8601), "netlist" {path, fnv1a64}, "overrides", "inputs".
std::string with_provenance(const std::string& json, const Provenance& provenance);

}  // namespace lever
