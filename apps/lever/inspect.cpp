#include <algorithm>
#include <iostream>

#include "apps/lever/commands.hpp"
#include "apps/lever/drive_modes.hpp"
#include "apps/lever/parameter_listing.hpp"
#include "core/model.hpp"

namespace lever::cli {
namespace {

const char* role_name(EquationRole role) {
  switch (role) {
    case EquationRole::Explicit: return "explicit";
    case EquationRole::Residual: return "residual";
    case EquationRole::Constraint: return "constraint";
    case EquationRole::Discrete: return "discrete";
  }
  return "";
}

}  // namespace

std::function<int()> add_inspect(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect", "Show the flattened, simplified system with each equation's provenance");
  auto model_path = std::make_shared<std::string>();
  auto equations = std::make_shared<bool>(false);
  auto variables = std::make_shared<bool>(false);
  auto constraints = std::make_shared<bool>(false);
  auto parameters = std::make_shared<bool>(false);
  auto mode_name = std::make_shared<std::string>();
  cmd->add_option("model", *model_path, "netlist (.toml)")->required();
  cmd->add_flag("--equations", *equations, "list the equations");
  cmd->add_flag("--variables", *variables, "list the variables");
  cmd->add_flag("--constraints", *constraints,
                "list the constraint forces (planetary tooth forces, clutch torques) with the equations that define them");
  cmd->add_flag("--parameters", *parameters,
                "list the parameters: value, unit, tunable (changed without a rebuild) or structural and why");
  cmd->add_option("--mode", *mode_name,
                  "with --constraints: only those acting in this mode of the netlist's [modes] (the clutches it locks)");
  return [=]() {
    auto model = load_model(*model_path);
    const FlatSystem& sys = model->system;
    const DaeLayout& layout = model->layout;
    const bool all = !*equations && !*variables && !*constraints && !*parameters;
    const auto name = [&](VarId v) { return sys.variables[v].name; };
    const auto table = [&](std::uint32_t t) { return sys.table_names[t]; };
    const auto table2 = [&](std::uint32_t t) { return sys.table2_names[t]; };
    if (*equations || all) {
      std::cout << "equations (" << layout.equations.size() << "):\n";
      for (const EquationInfo& e : layout.equations) {
        std::cout << "  [" << role_name(e.role) << "] 0 = " << sys.pool.to_string(e.expr, name, table, table2);
        if (e.solves != kNoVar) std::cout << "    (solves " << name(e.solves) << ")";
        std::cout << "\n      from " << e.component << ": " << e.text;
        if (e.differentiated) std::cout << " (differentiated " << e.differentiated << "x)";
        if (!e.where.file.empty()) std::cout << "  [" << e.where.file << ":" << e.where.line << "]";
        std::cout << "\n";
      }
    }
    if (!mode_name->empty() && !*constraints) throw InputError("--mode lists constraint forces: give --constraints too");
    if (*constraints) {
      std::vector<VarId> forces, idle;
      const DriveModes modes = mode_name->empty() ? DriveModes{} : read_drive_modes(*model_path, *model);
      const DriveMode* mode = nullptr;
      if (!mode_name->empty()) {
        mode = modes.find(*mode_name);
        if (!mode) {
          std::string known;
          for (const DriveMode& m : modes.modes) known += (known.empty() ? "" : ", ") + m.name;
          throw InputError("--mode " + *mode_name + ": the netlist's [modes] " +
                               (known.empty() ? std::string("section is missing") : "has " + known),
                           SourceLoc{*model_path});
        }
      }
      for (VarId v = 0; v < sys.variables.size(); ++v) {
        if (!sys.variables[v].constraint) continue;
        if (!mode || constraint_acts_in(sys.variables[v].component, *mode, modes)) forces.push_back(v);
        else idle.push_back(v);
      }
      if (mode) {
        std::cout << "mode " << mode->name;
        if (!modes.signal.empty()) std::cout << " (" << modes.signal << " = " << mode->value << ")";
        std::cout << ": " << mode->doc << "\n";
        std::cout << "locked:";
        for (const std::string& l : mode->locked) std::cout << " " << l;
        std::cout << (mode->locked.empty() ? " none\n" : "\n");
      }
      std::cout << (mode ? "active constraint forces (" : "constraint forces (") << forces.size() << "):\n";
      for (VarId v : forces) {
        const FlatVariable& var = sys.variables[v];
        std::cout << "  " << var.name << (var.unit.empty() ? "" : " [" + var.unit + "]") << ": " << var.doc << "\n";
        for (const FlatEquation& eq : sys.equations) {
          if (eq.origin != EquationOrigin::Component || eq.component != var.component) continue;
          const std::vector<VarId> used = sys.pool.variables(eq.residual);
          if (!std::binary_search(used.begin(), used.end(), v)) continue;
          std::cout << "      " << eq.text;
          if (!eq.where.file.empty()) std::cout << "  [" << eq.where.file << ":" << eq.where.line << "]";
          std::cout << "\n";
        }
      }
      if (mode) {
        std::cout << "not acting in " << mode->name << " (free or slipping: their torque is the friction law's, not a constraint):";
        for (VarId v : idle) std::cout << " " << sys.variables[v].name;
        std::cout << (idle.empty() ? " none\n" : "\n");
      }
    }
    if (*parameters) print_parameters(std::cout, sys);
    if (*variables || all) {
      std::cout << "variables:\n";
      std::vector<bool> is_state(sys.variables.size(), false);
      for (std::size_t i = 0; i < layout.n_states; ++i) is_state[layout.y_vars[i]] = true;
      for (VarId v : model->observable_variables()) {
        const FlatVariable& var = sys.variables[v];
        std::cout << "  " << var.name;
        if (!var.unit.empty()) std::cout << " [" << var.unit << "]";
        std::cout << (is_state[v] ? "  state" : "") << "  start " << var.start << (var.fixed ? " (fixed)" : "")
                  << "  = " << sys.pool.to_string(layout.value_of[v], name, table, table2) << "\n";
      }
    }
    return 0;
  };
}

}  // namespace lever::cli
