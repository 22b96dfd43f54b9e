#include "core/input_file.hpp"

#include <filesystem>

#include "core/error.hpp"

namespace lever {

void require_readable_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  const SourceLoc at{path, 0, 0};
  if (!fs::exists(status)) throw InputError("cannot open: no such file", at);
  if (fs::is_directory(status)) throw InputError("is a directory, not a file", at);
  if (!fs::is_regular_file(status)) throw InputError("is not a regular file (a device or a pipe)", at);
  const std::uintmax_t size = fs::file_size(path, error);
  if (!error && size > kMaxInputFileBytes)
    throw InputError("is " + std::to_string(size >> 20) + " MiB, larger than the " +
                         std::to_string(kMaxInputFileBytes >> 20) + " MiB an input file may be",
                     at);
}

}  // namespace lever
