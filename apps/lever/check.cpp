#include <iostream>

#include "apps/lever/commands.hpp"
#include "core/model.hpp"
#include "solvers/initializer.hpp"

namespace lever::cli {

std::function<int()> add_check(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Parse, flatten and analyse a netlist; print the system's size");
  auto model_path = std::make_shared<std::string>();
  cmd->add_option("model", *model_path, "netlist (.toml)")->required();
  return [model_path]() {
    auto model = load_model(*model_path);
    const DaeLayout& l = model->layout;
    const InitialValues init = initialize(*model->dae, model->system, l, model->netlist.settings.start_time);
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
    return 0;
  };
}

}  // namespace lever::cli
