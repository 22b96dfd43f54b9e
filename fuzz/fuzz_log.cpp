// A foreign log read through the shipped BMW i3 map (separator, encoding, units, scales).
#include "diagnose/log_import.hpp"
#include "diagnose/log_map.hpp"
#include "fuzz/fuzz_input.hpp"
#include "lever_paths.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const lever::diagnose::LogMap map =
      lever::diagnose::read_log_map(std::string(LEVER_SOURCE_DIR) + "/models/maps/bmw_i3_log.toml");
  const std::string path = lever::fuzz::input_file(lever::fuzz::as_text(data, size), ".csv");
  return lever::fuzz::expecting_lever_errors([&] { (void)lever::diagnose::read_mapped_recording(path, map); });
}
