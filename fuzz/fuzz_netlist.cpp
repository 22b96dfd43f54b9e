// A netlist as a file, read against the standard library, flattened and analysed (what
// `lever check` does before initializing). The library is read once; a netlist's own library
// files are read per input.
#include "core/model.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lever::fuzz::input_file(lever::fuzz::as_text(data, size), ".toml");
  return lever::fuzz::expecting_lever_errors([&] { (void)lever::load_model(path); });
}
