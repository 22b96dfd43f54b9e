// The lever command line: one function per subcommand, registered on a CLI11 app.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace lever::cli {

// Each registers its subcommand and returns the action to run when it is chosen.
std::function<int()> add_check(CLI::App& app);
std::function<int()> add_simulate(CLI::App& app);
std::function<int()> add_inspect(CLI::App& app);
std::function<int()> add_components(CLI::App& app);
std::function<int()> add_diagnose(CLI::App& app);
std::function<int()> add_check_log(CLI::App& app);
std::function<int()> add_plot(CLI::App& app);

}  // namespace lever::cli
