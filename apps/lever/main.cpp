// lever: acausal component-graph modeling for electrified powertrains.
// Exit codes: 0 success, 1 solver failure, 2 bad input (netlist, library, command line).
#include <iostream>
#include <map>
#include <new>

#include "apps/lever/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "lever_version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lever: acausal component-graph modeling for electrified powertrains"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("lever ") + LEVER_VERSION);
  lever::remove_temporaries_on_signal();  // an interrupted run leaves no half-written file
  std::map<const CLI::App*, std::function<int()>> actions;
  for (auto add : {lever::cli::add_check, lever::cli::add_simulate, lever::cli::add_inspect, lever::cli::add_components,
                   lever::cli::add_diagnose, lever::cli::add_check_log, lever::cli::add_plot}) {
    auto action = add(app);
    actions[app.get_subcommands({}).back()] = action;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --version exits 0, a bad command line 2
  }
  try {
    for (const CLI::App* sub : app.get_subcommands()) return actions.at(sub)();
  } catch (const lever::InputError& e) {
    std::cerr << "lever: error: " << e.formatted() << "\n";
    return 2;
  } catch (const lever::SolverError& e) {
    std::cerr << "lever: solver error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "lever: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {  // a failure lever did not foresee: still a message, never an abort
    std::cerr << "lever: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
