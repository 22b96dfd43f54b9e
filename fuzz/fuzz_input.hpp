// Shared by the fuzz targets: lever's own errors (bad input, a failed solve) are the expected
// answers to garbage; anything else escaping (another exception, a crash, a sanitizer report) is a
// finding. Readers that take a path get the input through a file of their own.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace lever::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A file holding the input, in the temporary directory, one per process and suffix.
inline std::string input_file(std::string_view contents, const std::string& suffix) {
  const std::string path = "/tmp/lever_fuzz_" + std::to_string(::getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(contents.data(), static_cast<long>(contents.size()));
  return path;
}

// Runs `body`, accepting InputError and SolverError; returns 0 as libFuzzer wants.
template <class Body>
int expecting_lever_errors(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const SolverError&) {
  }
  return 0;
}

}  // namespace lever::fuzz
