// Reading `lever simulate --summary-json` output in tests: the number after a path of keys.
#pragma once
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace lever::test {

// The number after "key": in a JSON text, looked up by a path of keys ("energy_MJ", "mgb"); NaN
// when a key is missing.
inline double json_number(const std::string& json, const std::vector<std::string>& path) {
  std::size_t at = 0;
  for (const std::string& key : path) {
    at = json.find("\"" + key + "\": ", at);
    if (at == std::string::npos) return NAN;
    at += key.size() + 4;
  }
  return std::strtod(json.c_str() + at, nullptr);
}

}  // namespace lever::test
