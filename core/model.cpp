#include "core/model.hpp"

#include "core/close_names.hpp"
#include "core/flatten.hpp"
#include "core/netlist.hpp"

namespace lever {

std::unique_ptr<Model> load_model(const std::string& netlist_path, const std::vector<std::string>& parameter_overrides,
                                  const NetlistEdit& edit) {
  auto model = std::make_unique<Model>();
  model->netlist = read_netlist(netlist_path);
  for (const std::string& assignment : parameter_overrides) set_parameter(model->netlist, assignment);
  model->library = Library::standard();
  for (const std::string& file : model->netlist.library_files) model->library.load(file);
  if (edit) edit(model->netlist, model->library);
  // an edit may name a library of the parts it adds (lever diagnose's effects)
  for (const std::string& file : model->netlist.library_files) model->library.load(file);
  model->system = flatten(model->netlist, model->library);
  // Part of flattening: the summary's integrals become states like any other.
  model->summary = add_summary_equations(model->netlist.summary, model->system);
  model->layout = analyze(model->system);
  model->dae = std::make_unique<CompiledDae>(model->system, model->layout);
  return model;
}

std::vector<VarId> Model::observable_variables() const {
  std::vector<VarId> out;
  for (VarId v = 0; v < layout.observable.size(); ++v)
    if (layout.observable[v]) out.push_back(v);
  return out;
}

std::vector<VarId> Model::signals(const std::string& comma_separated) const {
  std::vector<VarId> out;
  std::size_t start = 0;
  while (start <= comma_separated.size()) {
    std::size_t end = comma_separated.find(',', start);
    if (end == std::string::npos) end = comma_separated.size();
    std::string name = comma_separated.substr(start, end - start);
    while (!name.empty() && name.front() == ' ') name.erase(name.begin());
    while (!name.empty() && name.back() == ' ') name.pop_back();
    if (!name.empty()) {
      const VarId v = system.find(name);
      if (v == kNoVar || v >= layout.observable.size() || !layout.observable[v]) {
        std::vector<std::string> known;
        for (VarId o : observable_variables()) known.push_back(system.variables[o].name);
        throw InputError("unknown signal '" + name + "' in --signals" + did_you_mean(name, known) +
                         " (see `lever inspect --variables`)");
      }
      out.push_back(v);
    }
    start = end + 1;
  }
  if (out.empty()) throw InputError("--signals names no signal");
  return out;
}

}  // namespace lever
