#include "apps/lever/terminal_output.hpp"

#include <unistd.h>

#include <iostream>

namespace lever::cli {

bool results_to_terminal(const Results& results) {
  if (!::isatty(STDOUT_FILENO)) return false;
  std::cerr << "lever: " << results.signals() << " signals x " << results.rows()
            << " rows not printed on the terminal; write them with -o FILE.csv, -o FILE.mat or -o - "
               "(CSV on standard output)\n";
  return true;
}

}  // namespace lever::cli
