#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/lever/commands.hpp"
#include "apps/lever/option_checks.hpp"
#include "apps/lever/terminal_output.hpp"
#include "apps/lever/plot_data.hpp"
#include "apps/lever/plot_file.hpp"
#include "apps/lever/plot_model_signals.hpp"
#include "apps/lever/summary_report.hpp"
#include "core/atomic_file.hpp"
#include "core/drive_cycle.hpp"
#include "core/provenance.hpp"
#include "core/model.hpp"
#include "diagnose/drive_from_recording.hpp"
#include "diagnose/log_import.hpp"
#include "diagnose/replay.hpp"
#include "solvers/simulator.hpp"

namespace lever::cli {
namespace {

struct SimulateArgs {
  std::string model;
  std::optional<double> stop_time, interval, rtol;
  std::vector<std::string> sets;
  std::string output;
  std::string signals;
  std::string linear_solver = "auto";
  bool stats = false;
  std::string cycle;
  std::string map;
  std::string replay;
  std::string summary_json;
  std::string plot;
};

void print_csv(const Results& r) {
  std::cout << "time";
  for (const auto& n : r.names) std::cout << "," << n;
  std::cout << "\n";
  char buffer[32];
  for (std::size_t k = 0; k < r.rows(); ++k) {
    std::snprintf(buffer, sizeof buffer, "%.17g", r.time[k]);
    std::cout << buffer;
    for (std::size_t s = 0; s < r.signals(); ++s) {
      std::snprintf(buffer, sizeof buffer, "%.17g", r.at(k, s));
      std::cout << "," << buffer;
    }
    std::cout << "\n";
  }
}

// Keeps the first `count` signals: the summary's own variables were sampled too, but only
// the signals asked for are written.
void keep_first_signals(Results& r, std::size_t count) {
  if (count == r.signals()) return;
  std::vector<double> kept;
  kept.reserve(r.rows() * count);
  for (std::size_t k = 0; k < r.rows(); ++k)
    for (std::size_t s = 0; s < count; ++s) kept.push_back(r.at(k, s));
  r.values = std::move(kept);
  r.names.resize(count);
  r.descriptions.resize(count);
}

// The samples of each summary variable, which `outputs` holds (appended where not asked for).
std::vector<std::vector<double>> summary_samples(const Results& r, const std::vector<VarId>& outputs,
                                                 const std::vector<SummaryEntry>& entries) {
  std::vector<std::vector<double>> samples;
  for (const SummaryEntry& e : entries) {
    const std::size_t column = std::find(outputs.begin(), outputs.end(), e.variable) - outputs.begin();
    std::vector<double>& s = samples.emplace_back();
    for (std::size_t k = 0; k < r.rows(); ++k) s.push_back(r.at(k, column));
  }
  return samples;
}

// --cycle LOG --map MAP: the log read through the map drives the netlist's DriveCycle from the
// column the map names its output (cycle.v_target), the way lever diagnose drives it from a recording.
class LogCycle {
 public:
  LogCycle(const std::string& log, const std::string& map_path) {
    const diagnose::LogMap map = diagnose::read_log_map(map_path);
    std::cerr << diagnose::unmapped_columns_note({log}, map);
    map_file_ = map.file;
    recording_ = diagnose::read_mapped_recording(log, map);
    drive_ = std::make_unique<diagnose::RecordingDrive>(recording_);
  }

  void apply(Netlist& netlist, const Library& library) {
    drive_->drive_inputs(netlist, library);
    if (drive_->driven().empty())
      throw InputError("--map: the map names no output of the netlist's DriveCycle; map one, e.g. "
                       "\"cycle.v_target\" = { column = \"Velocity [km/h]\" }",
                       SourceLoc{map_file_, 0, 0});
    drive_->stop_at_end(netlist);
  }

  // Every mapped column must name a variable of the model, in a unit of its dimension.
  void check(const Model& model) const {
    diagnose::check_against_model(recording_, model.system, model.observable_variables());
  }

 private:
  std::string map_file_;
  diagnose::Recording recording_;
  std::unique_ptr<diagnose::RecordingDrive> drive_;  // refers to recording_; removes its tables
};

Provenance run_provenance(const SimulateArgs& args) {
  Provenance p{"lever.summary/1", args.model, args.sets, {}};
  if (!args.cycle.empty()) p.inputs.emplace_back("cycle", args.cycle);
  if (!args.map.empty()) p.inputs.emplace_back("map", args.map);
  return p;
}

}  // namespace

std::function<int()> add_simulate(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Simulate a netlist and write its signals (CSV or MAT)");
  auto args = std::make_shared<SimulateArgs>();
  cmd->add_option("model", args->model, "netlist (.toml)")->required();
  cmd->add_option("--stop-time", args->stop_time, "stop time [s] (default: the netlist's settings)")
      ->check(number_in(NumberRange::Finite));
  cmd->add_option("--interval", args->interval, "output interval [s]")->check(number_in(NumberRange::Positive));
  cmd->add_option("--rtol", args->rtol, "relative tolerance")->check(number_in(NumberRange::Positive));
  cmd->add_option("--set", args->sets, "parameter override inst.param=value (repeatable)");
  cmd->add_option("--output,-o", args->output, "result file, .csv or .mat; - for CSV on standard output (default: standard output unless it is a terminal)");
  cmd->add_option("--signals", args->signals, "comma-separated signals to write (default: every named variable)");
  cmd->add_option("--linear-solver", args->linear_solver, "auto (dense LU for small systems, else KLU), dense or klu")
      ->check(CLI::IsMember({"auto", "dense", "klu"}));
  cmd->add_flag("--stats", args->stats, "print solver statistics on standard error");
  cmd->add_option("--cycle", args->cycle,
                  "drive cycle for the netlist's DriveCycle: udds, hwfet, us06 (cycles/NAME.csv beside the netlist) "
                  "or a CSV file; the stop time becomes the cycle's end unless --stop-time is given");
  cmd->add_option("--map", args->map,
                  "column map (.toml) reading the --cycle file as a foreign log: the column it maps to the "
                  "DriveCycle's output (cycle.v_target) drives the model, in its unit (docs/diagnose.md)");
  cmd->add_option("--replay", args->replay,
                  "recording (or, with --map, log) to replay as lever diagnose compares it: its drives, context, "
                  "starts and recorded shaft torques; prints recorded against simulated battery energy")
      ->excludes("--cycle");
  cmd->add_option("--summary-json", args->summary_json, "write the netlist's [summary] values to this JSON file");
  cmd->add_option("--plot", args->plot, "draw the netlist's [plots] (without one: the states and --signals) into this file: "
                  ".html (interactive, with the summary) or .png");
  return [args]() {
    if (!args->replay.empty()) {
      std::cout << diagnose::describe_replay(diagnose::replay_recording(args->model, args->replay, args->map));
      return 0;
    }
    const auto start = std::chrono::steady_clock::now();
    OutputBatch output_files;  // every file of the run appears at its end, or none does
    check_writable({{"-o", args->output}, {"--summary-json", args->summary_json}, {"--plot", args->plot}});
    NetlistEdit edit;
    std::unique_ptr<LogCycle> log_cycle;
    if (!args->map.empty()) {
      if (args->cycle.empty()) throw InputError("--map needs --cycle LOG: the log whose mapped columns drive the model");
      log_cycle = std::make_unique<LogCycle>(args->cycle, args->map);
      edit = [&log_cycle](Netlist& net, const Library& library) { log_cycle->apply(net, library); };
    } else if (!args->cycle.empty()) {
      edit = [cycle = args->cycle](Netlist& net, const Library& library) { use_drive_cycle(net, library, cycle); };
    }
    if (!args->plot.empty()) check_plot_path(args->plot);
    auto model = load_model(args->model, args->sets, edit);
    if (log_cycle) log_cycle->check(*model);
    // Resolved before the run, so a misspelt plot fails in a second, not after the cycle.
    std::vector<BoundPlot> plots;
    std::vector<VarId> plain_plot;  // without [plots]: the states and --signals, one panel per unit
    if (!args->plot.empty()) {
      plots = bind_plots(read_plot_specs(args->model), *model);
      if (plots.empty()) plain_plot = default_plot_variables(*model, args->signals);
    }
    std::vector<VarId> outputs = args->signals.empty() ? model->observable_variables() : model->signals(args->signals);
    const std::size_t requested = outputs.size();
    for (const SummaryEntry& e : model->summary)
      if (std::find(outputs.begin(), outputs.end(), e.variable) == outputs.end()) outputs.push_back(e.variable);
    std::vector<VarId> plotted = plot_variables(plots);
    plotted.insert(plotted.end(), plain_plot.begin(), plain_plot.end());
    for (VarId v : plotted)
      if (std::find(outputs.begin(), outputs.end(), v) == outputs.end()) outputs.push_back(v);
    const Settings& s = model->netlist.settings;
    SimulationOptions options{s.start_time, args->stop_time.value_or(s.stop_time), args->interval.value_or(s.interval),
                              args->rtol.value_or(s.rtol), s.atol};
    options.max_step = s.max_step;
    if (args->linear_solver == "dense") options.linear_solver = LinearSolver::Dense;
    if (args->linear_solver == "klu") options.linear_solver = LinearSolver::Klu;
    if (!(options.stop_time > options.start_time)) throw InputError("--stop-time must be after the start time");
    if (options.interval < 0) throw InputError("--interval must be positive");
    const auto compiled = std::chrono::steady_clock::now();
    SolverStats stats;
    Results results = simulate(*model->dae, model->system, model->layout, options, outputs, &stats);
    const auto solved = std::chrono::steady_clock::now();
    const std::vector<double> summary =
        evaluate_summary(model->summary, results.time, summary_samples(results, outputs, model->summary));
    if (!args->plot.empty()) {
      char span[96];
      std::snprintf(span, sizeof span, "lever simulate, %g s to %g s", options.start_time, options.stop_time);
      write_plot_file(args->plot, PlotPage{model->netlist.name, span,
                                           plots.empty() ? default_figures(results, outputs, *model, plain_plot)
                                                         : build_figures(plots, results, outputs, model->summary, summary),
                                           model->summary, summary});
    }
    keep_first_signals(results, requested);
    const bool csv_on_stdout = args->output.empty() && !results_to_terminal(results);
    if (csv_on_stdout) print_csv(results);
    else if (!args->output.empty()) write_results(results, args->output);
    // Standard output carries the CSV unless the results went to a file.
    print_summary_table(csv_on_stdout || args->output == "-" ? std::cerr : std::cout, model->summary, summary);
    if (!args->summary_json.empty()) {
      const std::string json = with_provenance(summary_json(model->netlist.name, options.stop_time, model->summary, summary),
                                               run_provenance(*args));
      write_file_atomically(args->summary_json, [&](std::ostream& out) { out << json; });
    }
    output_files.commit();
    if (args->stats) {
      const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
      std::cerr << "solver " << stats.linear_solver << ", " << stats.size << " unknowns, " << stats.jacobian_nonzeros
                << " jacobian nonzeros\n"
                << "  steps                 " << stats.steps << "\n"
                << "  residual evaluations  " << stats.residual_evaluations << "\n"
                << "  jacobian evaluations  " << stats.jacobian_evaluations << "\n"
                << "  factorizations        " << stats.factorizations << " (symbolic: " << stats.symbolic_analyses
                << ")\n"
                << "  error test failures   " << stats.error_test_failures << "\n"
                << "  newton iterations     " << stats.nonlinear_iterations << " (" << stats.nonlinear_failures
                << " failures)\n"
                << "  events                " << stats.events << "\n"
                << "  init newton iterations " << stats.initialization_iterations << "\n"
                << "  compile time          " << ms(start, compiled) << " ms\n"
                << "  simulate time         " << ms(compiled, solved) << " ms\n";
    }
    return 0;
  };
}

}  // namespace lever::cli
