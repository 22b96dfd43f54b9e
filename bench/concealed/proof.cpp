// The proof run: the case list, and the child processes that make and diagnose the cases.
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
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
  std::seed_seq seq{options.seed, 0x9e3779b9u};
  std::mt19937 rng(seq);
  const auto add = [&](const std::string& effect) {
    ProofCase c;
    c.dir = options.out + "/case_" + std::to_string(cases.size() + 1);
    c.spec.effect = effect;
    c.spec.seed = static_cast<unsigned>(rng());
    const auto& sets = channel_set_names();
    c.spec.channels = sets[std::uniform_int_distribution<std::size_t>(0, sets.size() - 1)(rng)];
    std::vector<std::string> cycles = kCycles;
    std::shuffle(cycles.begin(), cycles.end(), rng);
    const std::size_t fitted = std::bernoulli_distribution(0.5)(rng) ? 1 : 2;
    c.spec.fit_cycles.assign(cycles.begin(), cycles.begin() + fitted);
    c.spec.holdout_cycles.assign(cycles.begin() + fitted, cycles.end());
    cases.push_back(c);
  };
  // Every kind as often as the count allows; which kinds get the extra cases is the seed's.
  std::vector<std::string> kinds = kind_names();
  std::shuffle(kinds.begin(), kinds.end(), rng);
  for (int k = 0; k < options.effects; ++k) add(kinds[k % kinds.size()]);
  for (int k = 0; k < options.nulls; ++k) add("null");
  return cases;
}

int run_proof(const ProofOptions& given) {
  ProofOptions options = given;
  std::filesystem::create_directories(options.out);
  const std::string seed_file = options.out + "/seed";
  if (options.seed == 0 && options.table_only) {
    std::ifstream in(seed_file);
    if (!(in >> options.seed)) throw std::runtime_error("--table-only needs --seed, or " + seed_file);
  }
  while (options.seed == 0) options.seed = std::random_device{}();
  write_file_atomically(seed_file, [&](std::ostream& out) { out << options.seed << "\n"; });
  std::cerr << "proof: seed " << options.seed << "\n";
  const std::vector<ProofCase> cases = proof_cases(options);
  std::vector<std::vector<std::string>> make, diagnose;
  for (const ProofCase& c : cases) {
    make.push_back({options.self, "make", "--effect", c.spec.effect, "--seed", std::to_string(c.spec.seed), "--fit",
                    join(c.spec.fit_cycles), "--holdout", join(c.spec.holdout_cycles), "--channels", c.spec.channels,
                    "--out", c.dir});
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
      missing.truth.kind = c.spec.effect;
      missing.truth.effect = c.spec.effect == "null" ? "none" : c.spec.effect;
      missing.channels = c.spec.channels;
      made.push_back(missing);
    }
    results.push_back(read_result(c.dir));
  }
  const std::string md = proof_markdown(
      made, results,
      "Draw: `lever_concealed proof --effects " + std::to_string(options.effects) + " --nulls " +
          std::to_string(options.nulls) + " --seed " + std::to_string(options.seed) + "`\n");
  write_file_atomically(options.out + "/proof.md", [&](std::ostream& out) { out << md; });
  std::cout << md;
  return failed == 0 ? 0 : 1;
}

}  // namespace lever::concealed
