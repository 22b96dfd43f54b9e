// Running a truth netlist on a cycle in-process, as `lever simulate NETLIST --cycle C --signals ...`.
#pragma once
#include <string>
#include <vector>

#include "solvers/results.hpp"

namespace lever::concealed {

// The signals at the netlist's output interval, repeated (event) times dropped: the later row kept.
Results simulate_on_cycle(const std::string& netlist, const std::string& cycle_file,
                          const std::vector<std::string>& signals);

// Column `name` of the results (std::runtime_error if absent).
std::vector<double> column(const Results& results, const std::string& name);

// Trapezoid integral of y over t, skipping NaN samples (a gap is bridged by one trapezoid).
double integral(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace lever::concealed
