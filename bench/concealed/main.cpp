// lever_concealed: recordings of the Volt EV with a concealed effect, and the proof of
// `lever diagnose` over many of them (bench/concealed/README.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "bench/concealed/concealed.hpp"
#include "bench/concealed/harness.hpp"

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string s; std::getline(in, s, ',');)
    if (!s.empty()) out.push_back(s);
  return out;
}

std::string self_path(const char* argv0) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::absolute(argv0).string() : p.string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lever::concealed;
  CLI::App app{"Concealed-effect recordings of the Volt EV and the proof of lever diagnose"};
  app.require_subcommand(1);

  CaseSpec spec;
  std::string fit = "udds,hwfet", holdout = "us06", case_out;
  auto* make = app.add_subcommand("make", "write one case: truth netlists, recordings, truth.json");
  make->add_option("--effect", spec.effect, "effect kind (bench/concealed/README.md) or null")->required();
  make->add_option("--seed", spec.seed, "seed")->required();
  make->add_option("--out", case_out, "case directory")->required();
  make->add_option("--fit", fit, "fitting cycles: udds, hwfet, us06 or CSV paths, comma separated");
  make->add_option("--holdout", holdout, "held-out cycles, comma separated");
  make->add_option("--sample-hz", spec.sample_hz, "recording sample rate [Hz]");
  make->add_option("--size", spec.size, "the effect's size in its kind's unit (default: drawn)");
  make->add_option("--channels", spec.channels, "recorded channel set: vi, vi_soc, vi_soc_temp, vi_soc_temp_motors");

  std::string case_dir;
  auto* run = app.add_subcommand("run-case", "diagnose one case, writing DIR/result.tsv");
  run->add_option("dir", case_dir, "case directory")->required();

  ProofOptions proof;
  auto* prove = app.add_subcommand("proof", "make and diagnose many cases, writing DIR/proof.md");
  prove->add_option("--effects", proof.effects, "effect cases (cycling through the effect kinds)");
  prove->add_option("--nulls", proof.nulls, "null cases");
  prove->add_option("--out", proof.out, "output directory")->required();
  prove->add_option("-j,--jobs", proof.jobs, "cases at a time (child processes)");
  prove->add_option("--seed", proof.seed, "the draw (default: a fresh one, written to DIR/seed and proof.md)");
  prove->add_flag("--table-only", proof.table_only, "only rewrite proof.md from the cases already run");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*make) {
      spec.fit_cycles = split(fit);
      spec.holdout_cycles = split(holdout);
      const CaseFiles c = make_case(spec, case_out);
      std::cout << c.truth_json << "\n";
      for (const auto& r : c.recordings) std::cout << r.path << (r.held_out ? " (held out)" : "") << "\n";
    } else if (*run) {
      const CaseResult r = run_case(case_dir);
      if (!r.error.empty()) std::cerr << "diagnosis failed: " << r.error << "\n";
      std::cout << case_dir << ": " << r.effect << " @ " << r.component << " in " << r.seconds << " s\n";
    } else if (*prove) {
      proof.self = self_path(argv[0]);
      return run_proof(proof);
    }
  } catch (const std::exception& e) {
    std::cerr << "lever_concealed: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
