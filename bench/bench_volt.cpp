// The Volt in EV mode (models/volt_ev.toml) and with its engine (models/volt_er.toml, from low
// SOC) on the EPA cycles: the forward DAE as `lever simulate --cycle` runs it, its compilation, and
// the fixed-step backward-facing evaluation of the same maps and losses (bench/backward_volt.hpp).
// bench/README.md, "The Volt on a drive cycle", has the tables.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "bench/backward_volt.hpp"
#include "core/drive_cycle.hpp"
#include "core/model.hpp"
#include "solvers/simulator.hpp"
#include "lever_paths.hpp"

namespace lever::bench {
namespace {

const std::string kVoltNetlist = std::string(LEVER_SOURCE_DIR) + "/models/volt_ev.toml";
const std::string kVoltErNetlist = std::string(LEVER_SOURCE_DIR) + "/models/volt_er.toml";

std::unique_ptr<Model> load_volt(const std::string& cycle, const std::string& netlist = kVoltNetlist) {
  return load_model(netlist, {}, [&](Netlist& net, const Library& library) { use_drive_cycle(net, library, cycle); });
}

// How much a [summary] entry's variable changed over a run, in SI (the results hold the summary's
// variables in its order), NaN if the netlist has no such entry.
double summary_change(const Model& model, const Results& results, const std::string& name) {
  const auto entry = std::find_if(model.summary.begin(), model.summary.end(), [&](const SummaryEntry& e) { return e.name == name; });
  if (entry == model.summary.end()) return NAN;
  const std::size_t column = static_cast<std::size_t>(entry - model.summary.begin());
  return results.at(results.rows() - 1, column) - results.at(0, column);
}

// Simulated seconds per second of CPU time: the "x real time" of the issue.
benchmark::Counter real_time_factor(double simulated_seconds) {
  return benchmark::Counter(simulated_seconds, benchmark::Counter::kIsIterationInvariantRate);
}

// load_model with the cycle set: read, flatten, analyse, compile (the process's fixed cost).
void VoltCompile(benchmark::State& state, const std::string& cycle) {
  for (auto _ : state) {
    std::unique_ptr<Model> model = load_volt(cycle);
    benchmark::DoNotOptimize(model.get());
    state.PauseTiming();  // freeing the model is not part of compiling it
    model.reset();
    state.ResumeTiming();
  }
}

// The integration as `lever simulate --cycle CYCLE --signals body.v` runs it: the settings'
// 0.1 s output grid, the summary's variables sampled (the summary needs them), nothing written.
void VoltSimulate(benchmark::State& state, const std::string& netlist, const std::string& cycle) {
  const std::unique_ptr<Model> model = load_volt(cycle, netlist);
  std::vector<VarId> outputs;
  for (const SummaryEntry& e : model->summary) outputs.push_back(e.variable);
  const SimulationOptions options = options_from(model->netlist.settings);
  SolverStats stats;
  double battery_MJ = 0, fuel_L = 0;
  for (auto _ : state) {
    stats = SolverStats{};  // simulate() adds to the counters
    Results results = simulate(*model->dae, model->system, model->layout, options, outputs, &stats);
    benchmark::DoNotOptimize(results.values.data());
    state.PauseTiming();
    battery_MJ = summary_change(*model, results, "battery_energy_MJ") / 1e6;
    fuel_L = summary_change(*model, results, "fuel_L") * 1e3;
    state.ResumeTiming();
  }
  const double cycle_seconds = options.stop_time - options.start_time;
  state.counters["x_real_time"] = real_time_factor(cycle_seconds);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["residuals"] = static_cast<double>(stats.residual_evaluations);
  state.counters["jacobians"] = static_cast<double>(stats.jacobian_evaluations);
  state.counters["factorizations"] = static_cast<double>(stats.factorizations);
  state.counters["events"] = static_cast<double>(stats.events);
  state.counters["error_test_failures"] = static_cast<double>(stats.error_test_failures);
  state.counters["battery_MJ"] = battery_MJ;
  if (!std::isnan(fuel_L)) state.counters["fuel_L"] = fuel_L;
}

// Backward-facing: the speed trace at fixed steps through the same maps and losses.
void VoltBackward(benchmark::State& state, const std::string& cycle, double step) {
  const BackwardVolt volt = BackwardVolt::load(kVoltNetlist, cycle);
  BackwardVoltEnergies energies;
  for (auto _ : state) {
    energies = volt.run(step);
    benchmark::DoNotOptimize(energies);
  }
  state.counters["x_real_time"] = real_time_factor(energies.duration);
  state.counters["steps"] = static_cast<double>(energies.steps);
  state.counters["battery_MJ"] = energies.battery / 1e6;
}

// Reading what the backward evaluation needs: netlist, library, cycle, maps and limit curves.
void VoltBackwardLoad(benchmark::State& state, const std::string& cycle) {
  for (auto _ : state) benchmark::DoNotOptimize(BackwardVolt::load(kVoltNetlist, cycle));
}

BENCHMARK_CAPTURE(VoltCompile, udds, std::string("udds"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltBackwardLoad, udds, std::string("udds"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltSimulate, udds, kVoltNetlist, std::string("udds"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltSimulate, hwfet, kVoltNetlist, std::string("hwfet"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltSimulate, us06, kVoltNetlist, std::string("us06"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltSimulate, er/udds, kVoltErNetlist, std::string("udds"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltSimulate, er/hwfet, kVoltErNetlist, std::string("hwfet"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltSimulate, er/us06, kVoltErNetlist, std::string("us06"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(VoltBackward, udds/1s, std::string("udds"), 1.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(VoltBackward, hwfet/1s, std::string("hwfet"), 1.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(VoltBackward, us06/1s, std::string("us06"), 1.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(VoltBackward, udds/0.1s, std::string("udds"), 0.1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(VoltBackward, hwfet/0.1s, std::string("hwfet"), 0.1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(VoltBackward, us06/0.1s, std::string("us06"), 0.1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace lever::bench
