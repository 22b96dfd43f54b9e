// lever plot: draws a result file after the run (what `lever simulate -o` wrote, CSV or MAT, or
// a recording in lever's format) as an interactive HTML page and/or a still PNG. By default one
// panel per unit; --signals picks (globs), --panels groups, --x plots against another signal;
// with --netlist the netlist's units fill in what the file does not say, and its [plots] are
// drawn when no selection is given.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/lever/commands.hpp"
#include "apps/lever/plot_file.hpp"
#include "apps/lever/plot_model_signals.hpp"
#include "apps/lever/plot_panels.hpp"
#include "apps/lever/plot_result_file.hpp"
#include "apps/lever/plot_spec.hpp"
#include "core/error.hpp"

namespace lever::cli {
namespace {

struct PlotArgs {
  std::string result, output, png, signals, x, panels, netlist;
};

std::string span_text(const SignalTable& table) {
  char text[96];
  std::snprintf(text, sizeof text, "%g s to %g s, %zu samples", table.time.front(), table.time.back(),
                table.time.size());
  return text;
}

PlotPage selected_plots(const PlotArgs& args, const SignalTable& table) {
  PlotPage page;
  page.model = table.file;
  std::vector<LineFigure> figures;
  if (!args.panels.empty()) {
    figures = panels_as_given(table, args.panels);
  } else {
    std::vector<std::size_t> chosen;
    if (!args.signals.empty()) chosen = select_signals(table, args.signals);
    else
      for (std::size_t k = 0; k < table.columns.size(); ++k)
        if (table.columns[k].name != args.x) chosen.push_back(k);
    if (chosen.empty()) throw InputError(table.file + " has no signal to plot");
    figures = panels_by_unit(table, chosen);
  }
  if (!args.x.empty()) {
    const SignalColumn* x = table.find(args.x);
    if (!x) {
      select_signals(table, args.x, "--x");  // names close matches, or throws for none
      throw InputError("--x '" + args.x + "': give one signal's full name, not a pattern");
    }
    for (LineFigure& f : figures) f = against(f, *x);
  }
  for (LineFigure& f : figures) page.figures.emplace_back(std::move(f));
  bool unknown = false;
  for (const SignalColumn& c : table.columns) unknown = unknown || !c.unit_known;
  if (unknown && args.netlist.empty())
    std::cerr << "lever: note: " << table.file << " does not give every signal's unit; "
              << "--netlist NETLIST takes them from the model\n";
  return page;
}

}  // namespace

std::function<int()> add_plot(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "Draw a result (.csv or .mat from simulate, or a recording) as an "
                                         "interactive HTML page or a PNG (docs/plotting.md)");
  auto args = std::make_shared<PlotArgs>();
  cmd->add_option("result", args->result, "result or recording file (.csv, .mat)")->required();
  cmd->add_option("--output,-o", args->output, "the page to write (.html)");
  cmd->add_option("--png", args->png, "a still picture to write (.png; drawn by headless Chromium)");
  cmd->add_option("--signals", args->signals, "comma-separated signals, globs allowed: 'mgb.*,battery.P'");
  cmd->add_option("--x", args->x, "plot against this signal instead of time (points)");
  cmd->add_option("--panels", args->panels, "panels as groups of signals: \"a,b;c\" (default: one per unit)");
  cmd->add_option("--netlist", args->netlist,
                  "the netlist that made the result: its units, and its [plots] when no signals are chosen");
  return [args]() {
    if (args->output.empty() && args->png.empty()) throw InputError("lever plot: give -o FILE.html or --png FILE.png");
    if (!args->output.empty() && std::filesystem::path(args->output).extension() != ".html")
      throw InputError("-o '" + args->output + "': lever plot writes .html (use --png for a picture)");
    if (!args->png.empty() && std::filesystem::path(args->png).extension() != ".png")
      throw InputError("--png '" + args->png + "': expected a .png file");
    SignalTable table = read_signal_file(args->result);
    std::unique_ptr<Model> model;
    if (!args->netlist.empty()) {
      model = load_model(args->netlist);
      add_model_units(table, *model);
    }
    const bool chosen = !args->signals.empty() || !args->panels.empty() || !args->x.empty();
    PlotPage page = model && !chosen && !read_plot_specs(args->netlist).empty()
                        ? netlist_plots(args->netlist, *model, table)
                        : selected_plots(*args, table);
    page.subtitle = "lever plot " + args->result + ": " + span_text(table);
    if (!args->output.empty()) write_plot_file(args->output, page);
    if (!args->png.empty()) write_plot_file(args->png, page);
    return 0;
  };
}

}  // namespace lever::cli
