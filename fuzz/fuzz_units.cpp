// Units and quantities as written in netlists and recording headers.
#include "core/units.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = lever::fuzz::as_text(data, size);
  lever::fuzz::expecting_lever_errors([&] { (void)lever::parse_unit(text); });
  lever::fuzz::expecting_lever_errors([&] {
    if (lever::looks_like_quantity(text)) (void)lever::parse_quantity(text);
  });
  return 0;
}
