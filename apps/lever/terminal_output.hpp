// A run without -o whose standard output is a terminal: hundreds of CSV columns would scroll
// past unread, so they are not printed, and a note says how to keep them.
#pragma once
#include "solvers/results.hpp"

namespace lever::cli {

// True (after printing the note on standard error) when standard output is a terminal and the
// CSV of `results` should therefore not be printed there.
bool results_to_terminal(const Results& results);

}  // namespace lever::cli
