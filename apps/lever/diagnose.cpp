// `lever diagnose`: the model against recordings, the effect it left out, fitted, inserted and
// checked on held-out recordings (docs/diagnose.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/lever/diagnose_report.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/provenance.hpp"
#include "diagnose/diagnosis.hpp"
#include "diagnose/diagnosis_json.hpp"
#include "diagnose/log_import.hpp"
#include "diagnose/verdict_words.hpp"

namespace lever::cli {
namespace {

struct DiagnoseArgs {
  std::string model;
  std::vector<std::string> recordings, holdouts;
  std::string map;
  std::string report;
  unsigned seed = 1;
};

std::string figure(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string percent(const std::optional<double>& v) { return v ? figure(*v) + " %" : std::string("n/a"); }

void print_baseline(const diagnose::Baseline& b) {
  std::cout << "baseline: " << b.recording;
  if (!b.driven.empty()) {
    std::cout << " (driving";
    for (const std::string& d : b.driven) std::cout << " " << d;
    std::cout << ")";
  }
  std::cout << "\n";
  if (!b.started.empty()) {
    std::cout << "  started from the recording:";
    for (const std::string& s : b.started) std::cout << (&s == &b.started.front() ? " " : ", ") << s;
    std::cout << "\n";
  }
  char line[160];
  std::snprintf(line, sizeof line, "  %-32s %14s %12s\n", "signal", "rmse", "nrmse");
  std::cout << line;
  for (const diagnose::SignalBaseline& s : b.signals) {
    std::snprintf(line, sizeof line, "  %-32s %14s %12s\n", s.name.c_str(), figure(s.figures.rmse).c_str(),
                  figure(s.figures.nrmse).c_str());
    std::cout << line;
  }
  std::cout << "  battery energy error: "
            << (b.battery_energy_error_pct ? figure(*b.battery_energy_error_pct) + " %"
                                           : std::string("n/a (needs battery.v and battery.i measured)"))
            << "\n";
}

void print_mismatch(const diagnose::Mismatch& m) {
  if (m.evidence.empty()) std::cout << "  mismatch: none found\n";
  for (const std::string& e : m.evidence) std::cout << "  mismatch: " << e << "\n";
}

void print_candidates(const std::vector<diagnose::CandidateResult>& candidates) {
  std::cout << "candidates (best first):\n";
  char line[320];
  for (const diagnose::CandidateResult& c : candidates) {
    const std::string where = c.channel.empty() ? c.component : c.channel;
    std::snprintf(line, sizeof line, "  %-6s %-22s %-12s dBIC %9s  held-out %7s %%  %s\n", c.passed ? "PASS" : "fail",
                  c.effect.c_str(), where.c_str(), figure(c.delta_bic_calibrated).c_str(), diagnose::gain_cell(c.holdout_gain_pct).c_str(),
                  c.reason.c_str());
    std::cout << line;
  }
}

// Each recording's battery-energy error before and after (the revised netlist replayed, as
// `lever simulate model_revised.toml --replay` gives it), the one the effects move most first.
void print_recordings(const diagnose::Diagnosis& d) {
  if (d.found.empty() || d.recordings.empty()) return;
  const auto order = diagnose::recordings_by_effect_share(d);
  std::cout << "  battery-energy error per recording, model as written -> revised model (replayed), largest effect first:\n";
  for (const diagnose::RecordingFigures* r : order) {
    char line[400];
    const auto pct = [](const std::optional<double>& v) { return v ? figure(*v) + " %" : std::string("n/a"); };
    const std::string after = r->after ? pct(r->after->energy_error_pct) : std::string("(the model is unchanged)");
    std::snprintf(line, sizeof line, "    %-10s %s: %s -> %s (noise allows %.2g %%)", r->held_out ? "held out" : "in-sample",
                  r->before.recording.c_str(), pct(r->before.energy_error_pct).c_str(), after.c_str(), r->allowed_energy_pct);
    std::cout << line;
    if (r->effect_energy_J) std::cout << "; the effects draw " << figure(*r->effect_energy_J / 1e6) << " MJ";
    std::cout << "\n";
  }
}

void print_verdict(const diagnose::Diagnosis& d) {
  std::cout << "verdict: " << d.verdict.effect;
  if (!d.verdict.component.empty()) std::cout << " in " << d.verdict.component;
  std::cout << "\n  " << d.verdict.explanation << "\n";
  if (!d.verdict.why.empty()) std::cout << "  why: " << d.verdict.why << "\n";
  if (!d.verdict.indistinguishable.empty()) {
    std::cout << "  the data fit these as well (a set, not a guess):";
    for (const std::string& s : d.verdict.indistinguishable) std::cout << " " << s;
    std::cout << "\n";
    for (const std::string& s : d.verdict.separations) std::cout << "    " << s << "\n";
  }
  const diagnose::HoldoutFigures& with_first = d.found.empty() ? d.holdout_after : d.found.front().holdout_after;
  std::cout << "  held out: battery-energy error " << percent(d.holdout_before.energy_error_pct) << " -> "
            << percent(with_first.energy_error_pct) << "\n";
  print_recordings(d);
  if (d.found.size() < 2 && d.remaining.effect == d.verdict.effect) return;
  // Each effect found was inserted and the recordings diagnosed again.
  for (std::size_t k = 1; k < d.found.size(); ++k) {
    const diagnose::FoundEffect& f = d.found[k];
    std::cout << "then, with the effects before it inserted: " << f.verdict.effect << " in " << f.verdict.component << "\n  "
              << f.verdict.explanation << "\n";
  }
  for (const diagnose::FoundEffect& f : d.found) {
    std::cout << "  " << f.verdict.effect << " as refitted with the others:";
    for (const diagnose::FittedParameter& p : f.verdict.parameters)  // the fixed ones too: kept as an earlier round left them
      std::cout << " " << p.name << " = " << figure(p.value) << (p.unit.empty() ? "" : " " + p.unit) << (p.fitted ? "" : " (fixed)");
    std::cout << "; energy";
    for (const auto& [file, joules] : f.energy_J) std::cout << " " << file << " " << figure(joules / 1e6) << " MJ";
    std::cout << "\n";
  }
  if (d.found.empty()) return;
  std::string names;
  for (const diagnose::FoundEffect& f : d.found) names += (names.empty() ? "" : ", ") + f.verdict.effect;
  // what the last round said, with every effect found in: nothing more, or a rest no candidate explains
  std::cout << "with " << names << " in the model: "
            << (d.remaining.effect == "unexplained" ? "a mismatch remains that no further candidate explains"
                                                    : "no further effect is needed")
            << "\n  " << d.remaining.explanation << "\n  held out with all of them: battery-energy error "
            << percent(d.holdout_before.energy_error_pct) << " -> " << percent(d.holdout_after.energy_error_pct) << "\n";
}

// A bar on the terminal while the fits run; off a terminal (a log, a pipe), a line per stage: each
// candidate as its fit begins, with the evaluations so far and the time since the start.
std::function<void(int, int, const std::string&)> progress_bar() {
  if (!::isatty(STDERR_FILENO)) {
    const auto started = std::chrono::steady_clock::now();
    auto last = std::make_shared<std::string>();
    return [started, last](int done, int total, const std::string& what) {
      const std::string stage = what.substr(0, what.find(' '));
      if (stage == *last) return;
      *last = stage;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::fprintf(stderr, "diagnose: %4d/%-4d %6.0f s  %s\n", done, total, seconds, what.c_str());
    };
  }
  return [](int done, int total, const std::string& what) {
    constexpr int kWidth = 30;
    const int filled = total > 0 ? std::min(kWidth, done * kWidth / total) : 0;
    std::fprintf(stderr, "\r  fitting [%s%s] %3d/%-3d %-50.50s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done, total, what.c_str());
    std::fflush(stderr);
  };
}

void write_report(const DiagnoseArgs& args, const diagnose::Diagnosis& d) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(args.report, error);
  if (error) throw InputError("--report: cannot create '" + args.report + "': " + error.message());
  const fs::path dir(args.report);
  OutputBatch outputs;  // the report's files appear together or not at all
  std::string revised;
  if (d.verdict.effect != "none" && d.verdict.effect != "unexplained") {
    revised = (dir / "model_revised.toml").string();
    const std::string base = fs::relative(fs::absolute(args.model), fs::absolute(dir)).string();
    std::vector<std::string> header{"The model as revised by lever diagnose: " + d.verdict.effect + " " + d.revised_where + ".",
                                    "Run it unchanged: lever simulate " + revised};
    if (d.revised_edit.added.empty() && d.revised_edit.changed.empty())
      header.push_back("The model itself was right: the recording's channel " + d.verdict.channel +
                       " reads the true value plus the fitted offset; this variant only records it.");
    write_file_atomically(revised, [&](std::ostream& out) { out << diagnose::effect_variant_text(d.revised_edit, base, header); });
  }
  Provenance provenance{"lever.diagnosis/1", args.model, {}, {}};
  for (const std::string& r : args.recordings) provenance.inputs.emplace_back("recording", r);
  for (const std::string& h : args.holdouts) provenance.inputs.emplace_back("holdout", h);
  if (!args.map.empty()) provenance.inputs.emplace_back("map", args.map);
  write_file_atomically((dir / "diagnosis.json").string(),
                        [&](std::ostream& out) { out << with_provenance(diagnose::diagnosis_json(d, revised), provenance); });
  write_file_atomically((dir / "report.html").string(),
                        [&](std::ostream& out) { out << diagnosis_report_html(d, args.model); });
  outputs.commit();
  std::cout << "report: " << (dir / "diagnosis.json").string() << ", " << (dir / "report.html").string()
            << (revised.empty() ? "" : ", " + revised) << "\n";
}

}  // namespace

std::function<int()> add_diagnose(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "diagnose", "Find what a model left out: compare with recordings, fit candidate effects, check on held-out ones");
  auto args = std::make_shared<DiagnoseArgs>();
  cmd->add_option("model", args->model, "netlist (.toml)")->required();
  cmd->add_option("--recording", args->recordings, "recording CSV to fit on: time, then model variables (repeatable)")
      ->required();
  cmd->add_option("--holdout", args->holdouts, "recording CSV never fitted on; carries the before/after figures (repeatable)");
  cmd->add_option("--map", args->map,
                  "column map (.toml) reading every recording and holdout as a foreign log: which log column is "
                  "which model variable, in which unit (docs/diagnose.md)");
  cmd->add_option("--report", args->report, "directory for diagnosis.json, model_revised.toml and report.html");
  cmd->add_option("--seed", args->seed, "seed of the fits' extra starting points (default 1)");
  return [args]() {
    // Before the fits, not after them: the report's directory must be (or be creatable as) writable.
    if (!args->report.empty())
      check_writable({{"--report", std::filesystem::is_directory(args->report)
                                       ? (std::filesystem::path(args->report) / "diagnosis.json").string()
                                       : args->report}});
    diagnose::DiagnoseRequest request{args->model, args->recordings, args->holdouts, args->seed, progress_bar(),
                                      args->map};
    if (!args->map.empty()) {
      std::vector<std::string> logs = args->recordings;
      logs.insert(logs.end(), args->holdouts.begin(), args->holdouts.end());
      std::cerr << diagnose::unmapped_columns_note(logs, diagnose::read_log_map(args->map));
    }
    const diagnose::Diagnosis d = diagnose::run_diagnosis(request);
    if (request.progress && ::isatty(STDERR_FILENO)) std::fprintf(stderr, "\r%*s\r", 100, "");
    for (const auto& [file, defects] : d.defects)
      if (!defects.empty()) std::cout << diagnose::describe_defects(file, defects);
    for (std::size_t r = 0; r < d.baselines.size(); ++r) {
      print_baseline(d.baselines[r]);
      print_mismatch(d.mismatches[r]);
    }
    if (args->holdouts.empty()) std::cout << "no --holdout recording: the held-out gate is skipped\n";
    print_candidates(d.candidates);
    print_verdict(d);
    if (!args->report.empty()) write_report(*args, d);
    return 0;
  };
}

}  // namespace lever::cli
