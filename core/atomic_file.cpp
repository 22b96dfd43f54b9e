#include "core/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.hpp"

namespace lever {
namespace {

// `error` is the errno captured right after the failing call; streams do not always set it.
InputError cannot_write(const std::string& path, int error) {
  const std::string reason = error != 0 ? std::strerror(error) : "write failed";
  return InputError("cannot write '" + path + "': " + reason);
}

// Temporaries not yet renamed, in fixed storage so that a signal handler can read them safely:
// a slot is filled before it is marked used and marked unused before it is reused.
constexpr std::size_t kSlots = 32;
struct Temporary {
  char path[4096] = {};
  volatile std::sig_atomic_t used = 0;
};
std::array<Temporary, kSlots> g_temporaries;

int register_temporary(const std::string& path) {
  if (path.size() >= sizeof(Temporary::path)) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (g_temporaries[i].used) continue;
    std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
    g_temporaries[i].used = 1;
    return static_cast<int>(i);
  }
  return -1;  // more than kSlots at once: still written, just not cleaned on a signal
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_temporaries[static_cast<std::size_t>(slot)].used = 0;
}

extern "C" void remove_temporaries_and_reraise(int signal_number) {
  for (Temporary& t : g_temporaries)
    if (t.used) ::unlink(t.path);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// A file waiting in its temporary for the batch's commit.
struct Pending {
  std::string temporary, path;
  int slot;
};
std::vector<Pending>* g_batch = nullptr;

bool is_device_or_pipe(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode) && !S_ISDIR(info.st_mode);
}

// Devices and pipes are not replaced (a rename onto /dev/null would replace the device): written in place.
void write_in_place(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path == "-") {
    write(std::cout);
    std::cout.flush();
    if (!std::cout) throw cannot_write("standard output", errno);
    return;
  }
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  if (!out) throw cannot_write(path, errno);
  write(out);
  out.close();
  if (out.fail()) throw cannot_write(path, errno);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path == "-" || is_device_or_pipe(path)) return write_in_place(path, write);
  // The pid keeps two processes writing the same path from sharing a temporary file.
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const int slot = register_temporary(temporary);
  const auto abandon = [&](int error) {
    std::remove(temporary.c_str());
    unregister_temporary(slot);
    return cannot_write(path, error);
  };
  errno = 0;
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw abandon(errno);

  errno = 0;  // so that a failed stream write below reports its own cause
  try {
    write(out);
  } catch (...) {
    out.close();
    std::remove(temporary.c_str());
    unregister_temporary(slot);
    throw;
  }
  out.close();  // flushes; a full disk shows up here at the latest
  if (out.fail()) throw abandon(errno);
  if (g_batch) {
    g_batch->push_back({temporary, path, slot});
    return;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw abandon(errno);
  unregister_temporary(slot);
}

OutputBatch::OutputBatch() {
  if (g_batch) throw std::logic_error("OutputBatch: one batch at a time");
  g_batch = new std::vector<Pending>;
}

OutputBatch::~OutputBatch() {
  if (!g_batch) return;
  for (const Pending& p : *g_batch) {
    std::remove(p.temporary.c_str());
    unregister_temporary(p.slot);
  }
  delete g_batch;
  g_batch = nullptr;
}

void OutputBatch::commit() {
  std::vector<Pending>* pending = g_batch;
  g_batch = nullptr;  // a failed rename below still removes what is left, here
  for (std::size_t i = 0; i < pending->size(); ++i) {
    const Pending& p = (*pending)[i];
    if (std::rename(p.temporary.c_str(), p.path.c_str()) != 0) {
      const int error = errno;
      for (std::size_t j = i; j < pending->size(); ++j) {
        std::remove((*pending)[j].temporary.c_str());
        unregister_temporary((*pending)[j].slot);
      }
      delete pending;
      throw cannot_write(p.path, error);
    }
    unregister_temporary(p.slot);
  }
  delete pending;
}

void check_writable(const std::vector<OutputPath>& outputs) {
  namespace fs = std::filesystem;
  for (const OutputPath& o : outputs) {
    if (o.path.empty() || o.path == "-") continue;
    const auto refuse = [&](const std::string& why) {
      return InputError(o.option + ": cannot write '" + o.path + "': " + why);
    };
    std::error_code error;
    const fs::file_status status = fs::status(o.path, error);
    if (fs::is_directory(status)) throw refuse("is a directory");
    if (fs::exists(status)) {
      if (::access(o.path.c_str(), W_OK) != 0) throw refuse(std::strerror(errno));
      if (!fs::is_regular_file(status)) continue;  // a device or a pipe, written in place
    }
    const fs::path parent = fs::path(o.path).parent_path();
    const std::string directory = parent.empty() ? "." : parent.string();
    if (!fs::is_directory(directory, error)) throw refuse("directory '" + directory + "' does not exist");
    // The temporary is created beside the file, so the directory itself must be writable.
    if (::access(directory.c_str(), W_OK | X_OK) != 0)
      throw refuse("directory '" + directory + "': " + std::strerror(errno));
  }
}

void remove_temporaries_on_signal() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&action.sa_mask);
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal_number, &action, nullptr);
}

}  // namespace lever
