// Reading back what `lever simulate -o` writes (CSV, MAT v4) and lever's recording format
// (docs/diagnose.md: a CSV whose headers may carry "[unit]"), for `lever plot`.
#pragma once
#include <string>

#include "apps/lever/plot_signals.hpp"

namespace lever::cli {

// By the extension (.csv or .mat). Units: a CSV header's "[unit]", a MAT description's "[unit]";
// none known otherwise. Throws InputError naming the file (and line, for a CSV) for anything
// that is not such a file.
SignalTable read_signal_file(const std::string& path);

}  // namespace lever::cli
