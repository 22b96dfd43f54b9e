#include "core/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/error.hpp"

namespace lever {
namespace {

// `error` is the errno captured right after the failing call; streams do not always set it.
InputError cannot_write(const std::string& path, int error) {
  const std::string reason = error != 0 ? std::strerror(error) : "write failed";
  return InputError("cannot write '" + path + "': " + reason);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  // The pid keeps two processes writing the same path from sharing a temporary file.
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  errno = 0;
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw cannot_write(path, errno);

  errno = 0;  // so that a failed stream write below reports its own cause
  try {
    write(out);
  } catch (...) {
    out.close();
    std::remove(temporary.c_str());
    throw;
  }
  const auto abandon = [&](int error) {
    std::remove(temporary.c_str());
    return cannot_write(path, error);
  };
  out.close();  // flushes; a full disk shows up here at the latest
  if (out.fail()) throw abandon(errno);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw abandon(errno);
}

}  // namespace lever
