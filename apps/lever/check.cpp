#include <cstdio>
#include <iostream>

#include "apps/lever/commands.hpp"
#include "core/model.hpp"
#include "core/name_list.hpp"
#include "core/netlist.hpp"
#include "core/netlist_variant.hpp"
#include "diagnose/candidates.hpp"
#include "diagnose/declared_tolerance.hpp"
#include "solvers/initializer.hpp"

namespace lever::cli {
namespace {

// A check failing after a variant's edits says which removal caused it.
InputError explained(const InputError& error, const std::string& path) {
  try {
    return explain_variant_error(error, read_netlist(path));
  } catch (const InputError&) {
    return error;  // the netlist itself does not read: the error is about that
  }
}

}  // namespace

std::function<int()> add_check(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Parse, flatten and analyse a netlist; print the system's size");
  auto model_path = std::make_shared<std::string>();
  cmd->add_option("model", *model_path, "netlist (.toml)")->required();
  return [model_path]() {
    std::unique_ptr<Model> model;
    try {
      model = load_model(*model_path);
    } catch (const InputError& e) {
      throw explained(e, *model_path);
    }
    const DaeLayout& l = model->layout;
    const InitialValues init = initialize(DaeContext(*model->dae), model->system, l, model->netlist.settings.start_time);
    std::cout << "model " << model->system.model_name << ": ok\n"
              << "  components               " << l.components << "\n"
              << "  variables (flattened)    " << l.flat_variables << "\n"
              << "  equations (flattened)    " << l.flat_equations << "\n"
              << "  aliases removed          " << l.aliases_removed << "\n"
              << "  unknowns                 " << l.unknowns << "\n"
              << "  equations differentiated " << l.differentiated << "\n"
              << "  states                   " << l.n_states << "\n"
              << "  solver unknowns          " << l.size() << " (" << l.n_states << " differential, "
              << l.size() - l.n_states << " algebraic)\n"
              << "  explicit assignments     " << l.explicit_count << "\n"
              << "  jacobian nonzeros        " << model->dae->jacobian_pattern().nnz() << "\n"
              << "  expression nodes         " << model->system.pool.size() << "\n"
              << "  initial values           consistent (" << init.newton_iterations << " Newton iterations, "
              << init.released.size() << " start values adjusted)\n";
    for (const std::string& line : describe_variant(model->netlist)) std::cout << "  " << line << "\n";
    std::vector<std::string> dropped_plots;
    inherited_section(*model_path, "plots", &dropped_plots);
    if (!dropped_plots.empty())
      std::cout << "    plots dropped (they name a removed instance): " << name_list(dropped_plots, 20) << "\n";
    // [diagnose], checked as diagnose reads it (a bad key is exit 2 here, not after a baseline)
    const diagnose::DeclaredTolerances declared = diagnose::declared_tolerances(*model_path, *model);
    diagnose::candidate_library(*model, {}, {}, {}, false, declared);
    std::vector<std::string> trusted;
    char text[160];
    for (const auto& [channel, tolerance] : declared.level) {
      std::snprintf(text, sizeof text, "%s level %.4g %s", channel.c_str(), tolerance,
                    model->system.variables[model->system.find(channel)].unit.c_str());
      trusted.push_back(text);
    }
    for (const auto& [parameter, fraction] : declared.parameter) {
      std::snprintf(text, sizeof text, "%s %.4g %%", parameter.c_str(), 100.0 * fraction);
      trusted.push_back(text);
    }
    if (!trusted.empty()) std::cout << "  diagnose tolerances      " << name_list(trusted, 20) << "\n";
    return 0;
  };
}

}  // namespace lever::cli
