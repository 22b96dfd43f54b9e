// A component library file: every type read, declarations and equations parsed.
#include "core/library.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lever::fuzz::input_file(lever::fuzz::as_text(data, size), ".toml");
  return lever::fuzz::expecting_lever_errors([&] {
    lever::Library library;
    library.load_file(path);
  });
}
