// The proof run: the case list, and the child processes that make and diagnose the cases.
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>

#include "bench/concealed/harness.hpp"
#include "core/atomic_file.hpp"

extern char** environ;

namespace lever::concealed {
namespace {

const std::vector<std::string> kCycles{"udds", "hwfet", "us06"};

// One command per task, up to `jobs` at a time; returns the number that failed.
int run_parallel(const std::vector<std::vector<std::string>>& commands, int jobs, const std::string& what) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  int failed = 0;
  while (done < commands.size()) {
    while (next < commands.size() && static_cast<int>(running.size()) < std::max(jobs, 1)) {
      std::vector<char*> argv;
      for (const auto& a : commands[next]) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
      if (rc != 0) throw std::runtime_error("posix_spawn " + commands[next][0] + ": " + std::strerror(rc));
      running[pid] = next++;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    ++done;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      ++failed;
      std::cerr << what << ": failed: " << commands[it->second].back() << "\n";
    }
    std::cerr << what << ": " << done << "/" << commands.size() << "\n";
    running.erase(it);
  }
  return failed;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

}  // namespace

std::vector<ProofCase> proof_cases(const ProofOptions& options) {
  std::vector<ProofCase> cases;
  const auto add = [&](const std::string& effect, unsigned seed) {
    ProofCase c;
    c.dir = options.out + "/case_" + std::to_string(cases.size() + 1);
    c.spec.effect = effect;
    c.spec.seed = seed;
    // The seed rotates which cycle is held out.
    for (std::size_t k = 0; k < kCycles.size(); ++k)
      (k == seed % kCycles.size() ? c.spec.holdout_cycles : c.spec.fit_cycles).push_back(kCycles[k]);
    cases.push_back(c);
  };
  const auto& names = effect_names();
  for (int k = 0; k < options.effects; ++k) add(names[k % names.size()], static_cast<unsigned>(k + 1));
  for (int k = 0; k < options.nulls; ++k) add("null", static_cast<unsigned>(1001 + k));
  return cases;
}

int run_proof(const ProofOptions& options) {
  std::filesystem::create_directories(options.out);
  const std::vector<ProofCase> cases = proof_cases(options);
  std::vector<std::vector<std::string>> make, diagnose;
  for (const ProofCase& c : cases) {
    make.push_back({options.self, "make", "--effect", c.spec.effect, "--seed", std::to_string(c.spec.seed), "--fit",
                    join(c.spec.fit_cycles), "--holdout", join(c.spec.holdout_cycles), "--out", c.dir});
    diagnose.push_back({options.self, "run-case", c.dir});
  }
  int failed = 0;
  if (!options.table_only) {
    failed += run_parallel(make, options.jobs, "make");
    failed += run_parallel(diagnose, options.jobs, "diagnose");
  }

  std::vector<CaseFiles> made;
  std::vector<CaseResult> results;
  for (const ProofCase& c : cases) {
    try {
      made.push_back(read_case(c.dir));
    } catch (const std::exception& e) {
      CaseFiles missing;
      missing.dir = c.dir;
      missing.truth.effect = c.spec.effect == "null" ? "none" : c.spec.effect;
      made.push_back(missing);
    }
    results.push_back(read_result(c.dir));
  }
  const std::string md = proof_markdown(made, results);
  write_file_atomically(options.out + "/proof.md", [&](std::ostream& out) { out << md; });
  std::cout << md;
  return failed == 0 ? 0 : 1;
}

}  // namespace lever::concealed
