// Running lever from tests: the library on a netlist with its own settings, and the CLI binary
// (LEVER_BINARY) with its exit code and output captured. Paths are under LEVER_SOURCE_DIR.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "lever_paths.hpp"

namespace lever::test {

inline std::string source_path(const std::string& relative) { return std::string(LEVER_SOURCE_DIR) + "/" + relative; }
inline std::string test_model(const std::string& file) { return source_path("tests/models/" + file); }

// A fresh empty directory, removed with everything in it when this goes out of scope.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("lever_tests_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    if (std::getenv("LEVER_KEEP_SCRATCH")) return;  // for inspecting a failed test's files
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) names.push_back(entry.path().filename());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct CliRun {
  int exit_code = -1;
  std::string out;  // standard output
  std::string err;  // standard error
};

// "a,b,c": the argument of --signals.
inline std::string signal_list(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ",") + name;
  return out;
}

// Runs `lever <arguments>` (each argument passed verbatim, shell-quoted here).
inline CliRun run_lever(const std::vector<std::string>& arguments) {
  const ScratchDirectory capture;
  std::string command = LEVER_BINARY;
  for (const std::string& argument : arguments) {
    std::string quoted = "'";
    for (char c : argument) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    command += " " + quoted + "'";
  }
  command += " >'" + capture.file("out") + "' 2>'" + capture.file("err") + "'";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_file(capture.file("out"));
  run.err = read_file(capture.file("err"));
  return run;
}

// Loads a netlist and simulates it with its [settings], sampling every observable variable.
inline Results simulate_netlist(const std::string& path, const std::vector<std::string>& overrides = {}) {
  const auto model = load_model(path, overrides);
  const SimulationOptions options = options_from(model->netlist.settings);
  return simulate(*model->dae, model->system, model->layout, options, model->observable_variables());
}

}  // namespace lever::test
