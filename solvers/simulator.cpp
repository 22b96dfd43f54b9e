#include "solvers/simulator.hpp"

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numeric>

#include "solvers/events.hpp"
#include "solvers/initializer.hpp"
#include "solvers/klu_solver.hpp"

namespace lever {
namespace {

// Owns every SUNDIALS object of one run, so that any exit path frees them.
struct IdaRun {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, yp = nullptr, id = nullptr, atol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;
  std::string last_message;

  const DaeContext* dae = nullptr;
  const EventHandler* events = nullptr;
  std::vector<double> jac_values;
  bool dense = false;
  long symbolic_analyses = 0;  // KLU: must stay 1 however many events re-initialize IDA

  ~IdaRun() {
    if (mem) IDAFree(&mem);
    if (solver) SUNLinSolFree(solver);
    if (matrix) SUNMatDestroy(matrix);
    for (N_Vector v : {y, yp, id, atol})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw SolverError(std::string("IDA setup failed in ") + what + " (flag " + std::to_string(flag) + ")");
}

int residual_fn(realtype t, N_Vector y, N_Vector yp, N_Vector r, void* data) {
  auto* run = static_cast<IdaRun*>(data);
  double* out = N_VGetArrayPointer(r);
  run->dae->residual(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), out);
  const std::size_t n = run->dae->size();
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(out[i])) return 1;  // recoverable: IDA retries with a smaller step
  return 0;
}

int jacobian_fn(realtype t, realtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix J, void* data, N_Vector,
                N_Vector, N_Vector) {
  auto* run = static_cast<IdaRun*>(data);
  const SparsePattern& p = run->dae->jacobian_pattern();
  run->dae->jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), cj, run->jac_values.data());
  if (run->dense) {
    SUNMatZero(J);
    for (int c = 0; c < p.cols; ++c)
      for (int k = p.col_start[c]; k < p.col_start[c + 1]; ++k) SM_ELEMENT_D(J, p.row[k], c) = run->jac_values[k];
    return 0;
  }
  // SUNMatZero clears the index arrays too, so the pattern is written every time.
  sunindextype* col_ptr = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rows = SUNSparseMatrix_IndexValues(J);
  double* values = SUNSparseMatrix_Data(J);
  for (int c = 0; c <= p.cols; ++c) col_ptr[c] = p.col_start[c];
  for (std::size_t k = 0; k < p.nnz(); ++k) {
    rows[k] = p.row[k];
    values[k] = run->jac_values[k];
  }
  return 0;
}

int crossing_fn(realtype t, N_Vector y, N_Vector yp, realtype* g, void* data) {
  static_cast<IdaRun*>(data)->events->root_functions(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), g);
  return 0;
}

void error_handler(int, const char*, const char*, char* message, void* data) {
  static_cast<IdaRun*>(data)->last_message = message;
}

void add_counters(void* mem, SolverStats& stats) {
  using Getter = int (*)(void*, long*);
  const std::pair<Getter, long SolverStats::*> counters[] = {
      {IDAGetNumSteps, &SolverStats::steps},
      {IDAGetNumResEvals, &SolverStats::residual_evaluations},
      {IDAGetNumJacEvals, &SolverStats::jacobian_evaluations},
      {IDAGetNumLinSolvSetups, &SolverStats::factorizations},
      {IDAGetNumErrTestFails, &SolverStats::error_test_failures},
      {IDAGetNumNonlinSolvIters, &SolverStats::nonlinear_iterations},
      {IDAGetNumNonlinSolvConvFails, &SolverStats::nonlinear_failures},
  };
  for (const auto& [get, field] : counters) {
    long value = 0;
    get(mem, &value);
    stats.*field += value;
  }
}

std::vector<double> output_times(const SimulationOptions& o) {
  const double interval = o.interval > 0 ? o.interval : (o.stop_time - o.start_time) / 500.0;
  std::vector<double> times;
  const auto count = static_cast<long>(std::floor((o.stop_time - o.start_time) / interval + 1e-9));
  for (long k = 0; k <= count; ++k) times.push_back(o.start_time + static_cast<double>(k) * interval);
  if (o.stop_time - times.back() > 1e-9 * interval) times.push_back(o.stop_time);
  return times;
}

std::string failure_report(IdaRun& run, const DaeLayout& layout, const FlatSystem& sys, int flag) {
  double t = 0, h = 0;
  IDAGetCurrentTime(run.mem, &t);
  IDAGetLastStep(run.mem, &h);
  const std::size_t n = layout.size();
  N_Vector weights = N_VClone(run.y), errors = N_VClone(run.y);
  std::vector<std::pair<double, VarId>> contributions;
  if (IDAGetErrWeights(run.mem, weights) == IDA_SUCCESS && IDAGetEstLocalErrors(run.mem, errors) == IDA_SUCCESS) {
    for (std::size_t i = 0; i < n; ++i)
      contributions.emplace_back(std::abs(NV_Ith_S(weights, i) * NV_Ith_S(errors, i)), layout.y_vars[i]);
  }
  N_VDestroy(weights);
  N_VDestroy(errors);
  std::sort(contributions.begin(), contributions.end(), std::greater<>());
  char head[160];
  std::snprintf(head, sizeof head, "the solver failed at t = %.9g s with step size %.3g s (IDA flag %d)", t, h, flag);
  std::string msg = head;
  if (!run.last_message.empty()) msg += ": " + run.last_message;
  if (!contributions.empty()) {
    msg += "\n  largest error contributions:";
    for (std::size_t k = 0; k < contributions.size() && k < 5; ++k)
    {
      char share[64];
      std::snprintf(share, sizeof share, " (weighted local error %.3g)", contributions[k].first);
      msg += "\n    " + sys.variables[contributions[k].second].name + share;
    }
  }
  return msg;
}

}  // namespace

Results simulate(const CompiledDae& dae, const FlatSystem&, const DaeLayout&, const SimulationOptions& options,
                 const std::vector<VarId>& outputs, SolverStats* stats) {
  DaeContext run(dae);
  return simulate(run, options, outputs, stats);
}

Results simulate(DaeContext& dae, const SimulationOptions& options, const std::vector<VarId>& outputs,
                 SolverStats* stats) {
  const FlatSystem& sys = dae.model().system();
  const DaeLayout& layout = dae.model().layout();
  Results results;
  for (VarId v : outputs) {
    results.names.push_back(sys.variables[v].name);
    results.descriptions.push_back(sys.variables[v].unit.empty() ? "" : "[" + sys.variables[v].unit + "]");
  }
  const DaeContext::Outputs sampler = dae.outputs(outputs);
  const std::vector<double> times = output_times(options);
  EventHandler events(dae, sys, layout, options.stop_time - options.start_time);
  events.prepare_start(options.start_time);
  InitialValues init = initialize(dae, sys, layout, options.start_time);
  const std::size_t n = dae.size(), ns = dae.states();
  std::vector<double> row(outputs.size());
  std::vector<double> full_yp(n, 0.0);
  std::copy(init.yp.begin(), init.yp.end(), full_yp.begin());
  if (events.any()) {
    events.iterate(options.start_time, init.y, full_yp, nullptr);
    // initial() turns false without an event: re-evaluate what depends on it (as Modelica does).
    events.started();
    events.iterate(options.start_time, init.y, full_yp, nullptr);
  }
  sampler.evaluate(options.start_time, init.y.data(), full_yp.data(), row.data());
  results.append_row(options.start_time, row);
  if (stats) {
    stats->initialization_iterations = init.newton_iterations;
    stats->size = n;
    stats->jacobian_nonzeros = dae.jacobian_pattern().nnz();
  }
  if (n == 0) {  // nothing to integrate: every signal is a function of time and the event state
    std::vector<double> none;
    std::vector<int> due(dae.relation_count());
    for (std::size_t k = 1; k < times.size(); ++k) {
      if (events.any()) {
        // Time events exactly; other relations follow their value at each output time.
        for (double t = events.next_time_event(times[k - 1], none, none, due); t <= times[k];
             t = events.next_time_event(t, none, none, due))
          events.iterate(t, none, none, due.data());
        events.iterate(times[k], none, none, nullptr);
      }
      sampler.evaluate(times[k], none.data(), none.data(), row.data());
      results.append_row(times[k], row);
    }
    if (stats) stats->events = events.events();
    return results;
  }

  IdaRun run;
  run.dae = &dae;
  run.events = &events;
  run.dense = options.linear_solver == LinearSolver::Dense ||
              (options.linear_solver == LinearSolver::Automatic && n <= kDenseLimit);
  run.jac_values.resize(dae.jacobian_pattern().nnz());
  check(SUNContext_Create(nullptr, &run.ctx), "SUNContext_Create");
  const auto len = static_cast<sunindextype>(n);
  run.y = N_VNew_Serial(len, run.ctx);
  run.yp = N_VNew_Serial(len, run.ctx);
  run.id = N_VNew_Serial(len, run.ctx);
  run.atol = N_VNew_Serial(len, run.ctx);
  for (std::size_t i = 0; i < n; ++i) {
    NV_Ith_S(run.y, i) = init.y[i];
    NV_Ith_S(run.yp, i) = full_yp[i];
    NV_Ith_S(run.id, i) = i < ns ? 1.0 : 0.0;
    NV_Ith_S(run.atol, i) = options.atol > 0 ? options.atol : options.rtol * std::max(1.0, std::abs(init.y[i]));
  }
  run.mem = IDACreate(run.ctx);
  if (!run.mem) throw SolverError("IDACreate failed");
  IDASetErrHandlerFn(run.mem, error_handler, &run);
  check(IDAInit(run.mem, residual_fn, options.start_time, run.y, run.yp), "IDAInit");
  check(IDASVtolerances(run.mem, options.rtol, run.atol), "IDASVtolerances");
  check(IDASetUserData(run.mem, &run), "IDASetUserData");
  check(IDASetId(run.mem, run.id), "IDASetId");
  // The error test watches the states only: the algebraic unknowns follow from them (index 1
  // after index reduction), and their kinks where a table or a limit bends (a loss map's grid
  // line, a torque clip) otherwise cost a step-size collapse each. UDDS on the Volt: 105,736
  // steps with them in the test, 23,455 without; every test's answer unchanged.
  check(IDASetSuppressAlg(run.mem, SUNTRUE), "IDASetSuppressAlg");
  // A step below 1e-12 of the horizon, or 10^5 steps between two outputs, means the solution is
  // escaping (a singularity, a chattering switch): fail with a report instead of crawling on.
  check(IDASetMaxNumSteps(run.mem, 100000), "IDASetMaxNumSteps");
  check(IDASetMinStep(run.mem, 1e-12 * (options.stop_time - options.start_time)), "IDASetMinStep");
  if (run.dense) {
    run.matrix = SUNDenseMatrix(len, len, run.ctx);
    run.solver = SUNLinSol_Dense(run.y, run.matrix, run.ctx);
  } else {
    run.matrix = SUNSparseMatrix(len, len, static_cast<sunindextype>(std::max<std::size_t>(1, dae.jacobian_pattern().nnz())),
                                 CSC_MAT, run.ctx);
    run.solver = klu_with_one_analysis(run.y, run.matrix, run.ctx, &run.symbolic_analyses);
  }
  if (!run.matrix || !run.solver) throw SolverError("could not create the linear solver");
  check(IDASetLinearSolver(run.mem, run.solver, run.matrix), "IDASetLinearSolver");
  check(IDASetJacFn(run.mem, jacobian_fn), "IDASetJacFn");
  const int n_relations = static_cast<int>(dae.relation_count());
  if (n_relations) check(IDARootInit(run.mem, n_relations, crossing_fn), "IDARootInit");
  std::vector<int> crossed(n_relations), due(n_relations);
  std::vector<double> y(init.y), yp(full_yp);
  // Time events are stopped at exactly; IDA searches for the state events between them.
  double t_event = INFINITY;
  const auto schedule = [&](double t) {
    t_event = events.next_time_event(t, y, yp, due);
    check(IDASetStopTime(run.mem, std::min(t_event, options.stop_time)), "IDASetStopTime");
  };
  schedule(options.start_time);

  for (std::size_t k = 1; k < times.size(); ++k) {
    double t_reached = 0;
    int flag = IDA_SUCCESS;
    for (;;) {
      flag = IDASolve(run.mem, times[k], &t_reached, run.y, run.yp, IDA_NORMAL);
      const bool state_event = flag == IDA_ROOT_RETURN;
      const bool time_event = flag == IDA_TSTOP_RETURN && t_reached == t_event;
      if (!state_event && !time_event) break;
      if (state_event) IDAGetRootInfo(run.mem, crossed.data());
      std::copy_n(N_VGetArrayPointer(run.y), n, y.begin());
      std::copy_n(N_VGetArrayPointer(run.yp), n, yp.begin());
      events.iterate(t_reached, y, yp, state_event ? crossed.data() : due.data());
      std::copy_n(y.begin(), n, N_VGetArrayPointer(run.y));
      std::copy_n(yp.begin(), n, N_VGetArrayPointer(run.yp));
      if (stats) add_counters(run.mem, *stats);  // IDAReInit resets IDA's own counters
      check(IDAReInit(run.mem, t_reached, run.y, run.yp), "IDAReInit");
      schedule(t_reached);
      if (t_reached >= times[k]) break;
    }
    if (flag < 0) throw SolverError(failure_report(run, layout, sys, flag));
    sampler.evaluate(t_reached, N_VGetArrayPointer(run.y), N_VGetArrayPointer(run.yp), row.data());
    results.append_row(times[k], row);
  }
  if (stats) {
    add_counters(run.mem, *stats);
    stats->linear_solver = run.dense ? "dense LU" : "KLU";
    stats->symbolic_analyses = run.symbolic_analyses;
    stats->events = events.events();
  }
  return results;
}

}  // namespace lever
