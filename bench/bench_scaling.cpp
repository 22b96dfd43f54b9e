// Scalability: compile and simulate time of the generated RC ladder and inertia chain against
// the number of sections N. Run through bench/run.sh (Release build, table of the results).
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>

#include "bench/netlists.hpp"
#include "core/flatten.hpp"
#include "core/model.hpp"
#include "core/netlist.hpp"
#include "solvers/simulator.hpp"

namespace lever::bench {
namespace {

using Generator = GeneratedNetlist (*)(int sections);

std::filesystem::path netlist_file(const GeneratedNetlist& netlist) {
  return write_netlist(netlist, std::filesystem::temp_directory_path() / "lever_bench");
}

void count_size(benchmark::State& state, const Model& model) {
  state.counters["unknowns"] = static_cast<double>(model.layout.size());
  state.counters["jac_nnz"] = static_cast<double>(model.dae->jacobian_pattern().nnz());
}

// load_model as the CLI runs it: read, flatten, analyse, compile.
void Compile(benchmark::State& state, Generator generate) {
  const std::filesystem::path path = netlist_file(generate(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    std::unique_ptr<Model> model = load_model(path.string());
    benchmark::DoNotOptimize(model.get());
    state.PauseTiming();  // freeing the model is not part of compiling it
    count_size(state, *model);
    model.reset();
    state.ResumeTiming();
  }
}

// The same pipeline as load_model, one phase at a time, to show which phase grows fastest.
// Phases are timed in CPU time, like the tables bench/run.sh prints.
void CompilePhases(benchmark::State& state, Generator generate) {
  const std::filesystem::path path = netlist_file(generate(static_cast<int>(state.range(0))));
  double read_ms = 0, flatten_ms = 0, analyze_ms = 0, compile_ms = 0;
  const auto lap = [](std::clock_t& since) {
    const std::clock_t now = std::clock();
    const double ms = 1e3 * static_cast<double>(now - since) / CLOCKS_PER_SEC;
    since = now;
    return ms;
  };
  for (auto _ : state) {
    std::clock_t t = std::clock();
    const Netlist netlist = read_netlist(path.string());
    const Library library = Library::standard();
    read_ms += lap(t);
    FlatSystem system = flatten(netlist, library);
    flatten_ms += lap(t);
    const DaeLayout layout = analyze(system);
    analyze_ms += lap(t);
    const CompiledDae dae(system, layout);
    compile_ms += lap(t);
    benchmark::DoNotOptimize(dae.size());
  }
  for (const auto& [name, total] : {std::pair{"read_ms", read_ms}, {"flatten_ms", flatten_ms},
                                    {"analyze_ms", analyze_ms}, {"compile_ms", compile_ms}})
    state.counters[name] = benchmark::Counter(total, benchmark::Counter::kAvgIterations);
}

// Integration over the netlist's horizon, sampling two variables (output is not the cost).
void run_simulation(benchmark::State& state, const GeneratedNetlist& netlist, LinearSolver solver) {
  const std::unique_ptr<Model> model = load_model(netlist_file(netlist).string());
  const std::vector<VarId> outputs = model->signals(netlist.signals);
  SimulationOptions options = options_from(model->netlist.settings);
  options.linear_solver = solver;
  SolverStats stats;
  for (auto _ : state) {
    stats = SolverStats{};  // simulate() adds to the counters
    Results results = simulate(*model->dae, model->system, model->layout, options, outputs, &stats);
    benchmark::DoNotOptimize(results.values.data());
  }
  count_size(state, *model);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["residuals"] = static_cast<double>(stats.residual_evaluations);
  state.counters["factorizations"] = static_cast<double>(stats.factorizations);
}

void Simulate(benchmark::State& state, Generator generate) {
  run_simulation(state, generate(static_cast<int>(state.range(0))), LinearSolver::Automatic);
}

// Dense LU against KLU on small ladders: where the automatic choice (kDenseLimit) switches.
void LinearSolverChoice(benchmark::State& state, LinearSolver solver) {
  run_simulation(state, rc_ladder(static_cast<int>(state.range(0))), solver);
}
BENCHMARK_CAPTURE(LinearSolverChoice, dense, LinearSolver::Dense)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(LinearSolverChoice, klu, LinearSolver::Klu)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);

// N = 10, 100, 1000, 10000 sections.
void sections(benchmark::internal::Benchmark* b) { b->RangeMultiplier(10)->Range(10, 10000)->Unit(benchmark::kMillisecond); }

BENCHMARK_CAPTURE(Compile, rc_ladder, &rc_ladder)->Apply(sections);
BENCHMARK_CAPTURE(Compile, inertia_chain, &inertia_chain)->Apply(sections);
BENCHMARK_CAPTURE(CompilePhases, rc_ladder, &rc_ladder)->Apply(sections);
BENCHMARK_CAPTURE(CompilePhases, inertia_chain, &inertia_chain)->Apply(sections);
BENCHMARK_CAPTURE(Simulate, rc_ladder, &rc_ladder)->Apply(sections);
BENCHMARK_CAPTURE(Simulate, inertia_chain, &inertia_chain)->Apply(sections);

}  // namespace
}  // namespace lever::bench

BENCHMARK_MAIN();
