// A recording CSV (time, then model variables with units in their headers), and its defects.
#include "diagnose/recording.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lever::fuzz::input_file(lever::fuzz::as_text(data, size), ".csv");
  return lever::fuzz::expecting_lever_errors([&] { (void)lever::diagnose::read_recording(path); });
}
