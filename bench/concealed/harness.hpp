// The proof of `lever diagnose`: cases with a concealed effect, the diagnosis run on each, and
// the table of how often it named the truth (proof.md).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/concealed/concealed.hpp"

namespace lever::concealed {

// What one diagnosis said, as run-case writes it to result.tsv.
struct CaseResult {
  std::string error;  // non-empty: the diagnosis threw this
  std::string effect, component, channel;
  std::map<std::string, double> parameters;  // fitted, SI
  std::vector<std::string> indistinguishable;  // "effect@component" the verdict reports as fitting alike
  std::vector<std::string> later;              // "effect@component" found after the verdict, in later rounds
  std::optional<double> energy_before, energy_after;  // held-out battery-energy error, %
  double seconds = 0;
  double cpu_seconds = 0;  // CPU time of the diagnosis over all its threads: its time on one core
};

// Runs the diagnosis of the case in dir (models/volt_ev.toml on its recordings) and writes
// dir/result.tsv; a diagnosis that throws is recorded as an error, not rethrown.
CaseResult run_case(const std::string& dir);
CaseResult read_result(const std::string& dir);

struct ProofOptions {
  int effects = 40;  // effect cases, cycling through effect_names()
  int nulls = 20;
  std::string out;
  int jobs = 1;
  std::string self;  // this executable, for the child processes
  bool table_only = false;  // only tabulate the cases already made and run
};

// The case list of a proof run: DIR/case_K with its spec.
struct ProofCase {
  std::string dir;
  CaseSpec spec;
};
std::vector<ProofCase> proof_cases(const ProofOptions& options);

// Makes and runs every case (up to `jobs` child processes at a time) and writes DIR/proof.md.
// Returns 0, or 1 when a child process failed.
int run_proof(const ProofOptions& options);

// proof.md from the cases (made) and their results.
std::string proof_markdown(const std::vector<CaseFiles>& cases, const std::vector<CaseResult>& results);

}  // namespace lever::concealed
