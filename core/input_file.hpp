// What every input file must be before it is read: a regular file of a sane size. A directory,
// /dev/zero or a pipe that never ends is refused with a message instead of read forever.
#pragma once
#include <cstdint>
#include <string>

namespace lever {

// Larger input files than this are refused (the largest shipped table is well under 1 MB).
inline constexpr std::uintmax_t kMaxInputFileBytes = 256u << 20;

// Throws InputError at `path` when it does not exist, is a directory, is not a regular file or
// is larger than kMaxInputFileBytes.
void require_readable_file(const std::string& path);

}  // namespace lever
