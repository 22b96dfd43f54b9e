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
  std::optional<double> energy_before, energy_after;  // held-out battery-energy error, %, pooled
  // Per held-out recording (file name): its battery-energy error [%] before and after, from
  // diagnose's traces (the measured v*i against the simulated, over the samples measured).
  std::map<std::string, std::pair<double, double>> holdout_energy;
  std::string explanation;  // the verdict in diagnose's words
  double seconds = 0;
  double cpu_seconds = 0;  // CPU time of the diagnosis over all its threads: its time on one core
};

// Runs the diagnosis of the case in dir (models/volt_ev.toml on its recordings) and writes
// dir/result.tsv; a diagnosis that throws is recorded as an error, not rethrown.
CaseResult run_case(const std::string& dir);
CaseResult read_result(const std::string& dir);

struct ProofOptions {
  int effects = 40;  // effect cases, cycling through kind_names() in an order the seed shuffles
  int nulls = 20;
  unsigned seed = 0;  // the draw; 0: a fresh one from std::random_device (proof.md records it)
  std::string out;
  int jobs = 1;
  std::string self;  // this executable, for the child processes
  bool table_only = false;  // only tabulate the cases already made and run
};

// The case list of a proof run: DIR/case_K with its spec. Per case the seed draws the channel set,
// which of udds, hwfet and us06 are fitted (one or two) and which held out (the rest), and the
// case's own seed (its effect's size and parameters, the start states, the noise). Deterministic
// for a given options.seed (which must be set: run_proof draws one when it is 0).
struct ProofCase {
  std::string dir;
  CaseSpec spec;
};
std::vector<ProofCase> proof_cases(const ProofOptions& options);

// Makes and runs every case (up to `jobs` child processes at a time) and writes DIR/proof.md.
// Returns 0, or 1 when a child process failed.
int run_proof(const ProofOptions& options);

// How one case scored (proof_score.cpp).
struct Score {
  bool named = false;       // library kind: the right effect, or it within the verdict's set; out of
                            // the library: a discovered form (not a template, none or unexplained)
  bool top1 = false;        // library kind: the verdict itself is the right effect
  bool component = false;   // the verdict's component is the truth's
  bool template_name = false;  // out of the library: given a template's name (never right)
  bool detected = false;    // the verdict is not `none`
  bool parameters = false;  // named, and every truth parameter within 15 % (thresholds within 1 K)
  std::string parameter_text;
  double moved_holdout_pct = 0;  // largest |share| the effect moves a held-out recording's energy, %
  double moved_fit_pct = 0;      // the same over the fitting recordings
  bool energy_matters = false;   // moved_holdout_pct >= 2
  std::optional<double> energy_after_pct;  // largest |held-out energy error| after, over the recordings
  bool energy_ok = false;        // energy_after_pct < 2
  bool false_positive = false;   // null case: an effect named
  bool null_unexplained = false;  // null case: `unexplained`
};
Score score(const CaseFiles& c, const CaseResult& r);

// proof.md from the cases (made) and their results; `header` goes under the title.
std::string proof_markdown(const std::vector<CaseFiles>& cases, const std::vector<CaseResult>& results,
                           const std::string& header = "");

}  // namespace lever::concealed
