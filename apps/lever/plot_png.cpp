#include "apps/lever/plot_png.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

extern char** environ;

namespace lever::cli {
namespace fs = std::filesystem;
namespace {

// A private directory for the page, the picture and Chromium's profile; removed on the way out.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "lever-png-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw InputError("--png: cannot make a temporary directory in " + pattern);
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

// Runs the program with its output and errors discarded (Chromium is chatty); its exit status.
int run_quietly(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool executable(const fs::path& p) { return access(p.c_str(), X_OK) == 0 && !fs::is_directory(p); }

}  // namespace

std::string chromium_program() {
  if (const char* chosen = std::getenv("LEVER_CHROMIUM"); chosen && *chosen) return chosen;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin");
  for (std::string dir; std::getline(dirs, dir, ':');)
    for (const char* name : {"chromium", "chromium-browser"})
      if (!dir.empty() && executable(fs::path(dir) / name)) return (fs::path(dir) / name).string();
  return "";
}

void write_page_png(const std::string& html, double width, double height, const std::string& png_path) {
  const std::string chromium = chromium_program();
  if (chromium.empty())
    throw InputError("--png '" + png_path + "': no Chromium to draw it with (install Debian's chromium, as "
                     "scripts/setup.sh does, or set LEVER_CHROMIUM)");
  const ScratchDir dir;
  const fs::path page = dir / "page.html", shot = dir / "page.png";
  {
    std::ofstream out(page, std::ios::binary);
    out << html;
    if (!out) throw InputError("--png: cannot write the page to " + page.string());
  }
  const std::string size =
      std::to_string(std::lround(width)) + "," + std::to_string(std::lround(height));
  // Offline and without a profile of anybody's: the page needs nothing from outside.
  const int status = run_quietly({chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                                  "--no-first-run", "--disable-background-networking", "--disable-component-update",
                                  "--disable-sync", "--hide-scrollbars", "--user-data-dir=" + (dir / "profile").string(),
                                  "--window-size=" + size, "--virtual-time-budget=5000",
                                  "--screenshot=" + shot.string(), "file://" + page.string()});
  std::ifstream in(shot, std::ios::binary);
  const std::string picture((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (status != 0 || picture.size() < 8 || picture.compare(1, 3, "PNG") != 0)
    throw InputError("--png '" + png_path + "': " + chromium + " wrote no picture (exit status " +
                     std::to_string(status) + ")");
  write_file_atomically(png_path, [&](std::ostream& out) { out << picture; });
}

}  // namespace lever::cli
