#include "apps/lever/plot_model_signals.hpp"

#include <algorithm>
#include <iostream>

#include "apps/lever/plot_data.hpp"
#include "apps/lever/plot_panels.hpp"
#include "core/error.hpp"

namespace lever::cli {
namespace {

// lever's results hold SI values: a variable declared in another unit is labelled by the SI form
// of its dimension (as plot_data.cpp labels axes).
void unit_of_variable(SignalColumn& c, const Model& model, VarId v) {
  const std::string& declared = model.system.variables[v].unit;
  c.unit_known = true;
  c.unit = Unit{};
  c.unit_text = declared;
  if (declared.empty()) return;
  const Unit u = parse_unit(declared);
  if (!is_coherent_si(u)) c.unit_text = u.dim.dimensionless() ? "" : u.dim.to_string();
}

}  // namespace

SignalTable signal_table(const Results& results, const std::vector<VarId>& columns, const Model& model,
                         const std::string& file) {
  SignalTable table;
  table.file = file;
  table.time = results.time;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    SignalColumn& c = table.columns.emplace_back();
    c.name = model.system.variables[columns[k]].name;
    unit_of_variable(c, model, columns[k]);
    c.si.resize(results.rows());
    for (std::size_t row = 0; row < results.rows(); ++row) c.si[row] = results.at(row, k);
  }
  return table;
}

void add_model_units(SignalTable& table, const Model& model) {
  for (SignalColumn& c : table.columns) {
    if (c.unit_known) continue;
    const VarId v = model.system.find(c.name);
    if (v == kNoVar) continue;
    unit_of_variable(c, model, v);
  }
}

PlotPage netlist_plots(const std::string& netlist_path, const Model& model, const SignalTable& table) {
  std::vector<PlotSpec> specs = read_plot_specs(netlist_path);
  const std::vector<BoundPlot> bound = bind_plots(specs, model);
  // The table as a run's results, one column per variable a plot or the summary reads.
  std::vector<VarId> columns;
  Results results;
  results.time = table.time;
  std::vector<const SignalColumn*> sources;
  const auto add = [&](VarId v) {
    if (std::find(columns.begin(), columns.end(), v) != columns.end()) return true;
    const SignalColumn* c = table.find(model.system.variables[v].name);
    if (!c) return false;
    columns.push_back(v);
    sources.push_back(c);
    return true;
  };
  for (std::size_t k = 0; k < bound.size(); ++k)
    for (const PlotAxis* axis : {&bound[k].left, &bound[k].right})
      for (std::size_t n = 0; n < axis->variables.size(); ++n)
        if (!add(axis->variables[n]))
          throw InputError(table.file + " has no column '" + axis->names[n] + "', which plot '" + specs[k].key +
                               "' draws (simulate with it among --signals, or choose --signals here)",
                           specs[k].where);
  bool summary_complete = true;
  for (const SummaryEntry& e : model.summary) summary_complete = add(e.variable) && summary_complete;
  results.names.resize(columns.size());
  results.values.resize(columns.size() * table.time.size());
  for (std::size_t row = 0; row < table.time.size(); ++row)
    for (std::size_t k = 0; k < columns.size(); ++k) results.values[row * columns.size() + k] = sources[k]->si[row];
  std::vector<double> summary;
  if (summary_complete) {
    std::vector<std::vector<double>> samples;
    for (const SummaryEntry& e : model.summary)
      samples.push_back(sources[std::find(columns.begin(), columns.end(), e.variable) - columns.begin()]->si);
    summary = evaluate_summary(model.summary, table.time, samples);
  }
  std::vector<BoundPlot> drawable;
  for (std::size_t k = 0; k < bound.size(); ++k) {
    if (bound[k].kind == PlotKind::Bars && !summary_complete) {
      std::cerr << "lever: note: plot '" << specs[k].key << "' left out: " << table.file
                << " lacks a variable of the [summary]\n";
      continue;
    }
    drawable.push_back(bound[k]);
  }
  PlotPage page;
  page.model = model.netlist.name;
  page.figures = build_figures(drawable, results, columns, model.summary, summary);
  if (summary_complete) page.summary = model.summary, page.summary_values = summary;
  return page;
}

std::vector<VarId> default_plot_variables(const Model& model, const std::string& signals) {
  std::vector<VarId> out;
  for (std::size_t k = 0; k < model.layout.n_states; ++k) {
    const VarId v = model.layout.y_vars[k];
    if (v < model.layout.observable.size() && model.layout.observable[v]) out.push_back(v);
  }
  if (!signals.empty())
    for (VarId v : model.signals(signals))
      if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  return out.empty() ? model.observable_variables() : out;
}

std::vector<Figure> default_figures(const Results& results, const std::vector<VarId>& columns, const Model& model,
                                    const std::vector<VarId>& variables) {
  const SignalTable table = signal_table(results, columns, model, model.netlist.name);
  std::vector<std::size_t> chosen;
  for (VarId v : variables) chosen.push_back(std::find(columns.begin(), columns.end(), v) - columns.begin());
  std::vector<Figure> out;
  for (LineFigure& f : panels_by_unit(table, chosen)) out.emplace_back(std::move(f));
  return out;
}

}  // namespace lever::cli
