#include "bench/concealed/simulate_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/drive_cycle.hpp"
#include "core/model.hpp"
#include "solvers/simulator.hpp"

namespace lever::concealed {

Results simulate_on_cycle(const std::string& netlist, const std::string& cycle_file,
                          const std::vector<std::string>& signals) {
  auto model = load_model(netlist, {}, [&](Netlist& n, const Library& l) { use_drive_cycle(n, l, cycle_file); });
  std::string names;
  for (const auto& s : signals) names += (names.empty() ? "" : ",") + s;
  const Results raw = simulate(*model->dae, model->system, model->layout, options_from(model->netlist.settings),
                               model->signals(names));
  Results out;
  out.names = raw.names;
  out.descriptions = raw.descriptions;
  std::vector<double> row(raw.signals());
  for (std::size_t k = 0; k < raw.rows(); ++k) {
    for (std::size_t s = 0; s < row.size(); ++s) row[s] = raw.at(k, s);
    if (!out.time.empty() && raw.time[k] <= out.time.back()) {
      out.time.pop_back();
      out.values.resize(out.values.size() - row.size());
    }
    out.append_row(raw.time[k], row);
  }
  return out;
}

std::vector<double> column(const Results& results, const std::string& name) {
  const auto it = std::find(results.names.begin(), results.names.end(), name);
  if (it == results.names.end()) throw std::runtime_error("no signal " + name + " in the results");
  const std::size_t s = it - results.names.begin();
  std::vector<double> y(results.rows());
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = results.at(k, s);
  return y;
}

double integral(const std::vector<double>& t, const std::vector<double>& y) {
  double sum = 0;
  std::size_t last = t.size();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::isnan(y[k])) continue;
    if (last < t.size()) sum += 0.5 * (y[k] + y[last]) * (t[k] - t[last]);
    last = k;
  }
  return sum;
}

}  // namespace lever::concealed
