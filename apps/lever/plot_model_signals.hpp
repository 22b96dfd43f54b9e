// Between a model and the signals of a run: units from the model's variables, and a netlist's
// [plots] drawn from a table of signals (a result read back by `lever plot`).
#pragma once
#include <string>
#include <vector>

#include "apps/lever/plot_file.hpp"
#include "apps/lever/plot_signals.hpp"
#include "core/model.hpp"
#include "solvers/results.hpp"

namespace lever::cli {

// The columns of a run, each with its variable's declared unit (SI, as the results hold).
SignalTable signal_table(const Results& results, const std::vector<VarId>& columns, const Model& model,
                         const std::string& file);

// A column with no unit of its own takes its variable's, when the model has that variable.
void add_model_units(SignalTable& table, const Model& model);

// The netlist's [plots] from the table: figures, and the [summary] when its variables are all in
// the table (else no summary, and its bar plots are left out with a note on standard error).
// Throws InputError at the plot for a variable the table lacks.
PlotPage netlist_plots(const std::string& netlist_path, const Model& model, const SignalTable& table);

// What `simulate --plot` draws for a netlist without [plots]: its states (the variables IDA
// integrates) and the --signals given, once each; every observable variable when both are none.
std::vector<VarId> default_plot_variables(const Model& model, const std::string& signals);

// Those variables of a run, one panel per unit.
std::vector<Figure> default_figures(const Results& results, const std::vector<VarId>& columns, const Model& model,
                                    const std::vector<VarId>& variables);

}  // namespace lever::cli
