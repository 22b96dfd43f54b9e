// A column map (.toml) for foreign logs.
#include "diagnose/log_map.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lever::fuzz::input_file(lever::fuzz::as_text(data, size), ".toml");
  return lever::fuzz::expecting_lever_errors([&] { (void)lever::diagnose::read_log_map(path); });
}
