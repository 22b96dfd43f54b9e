#include "bench/concealed/case_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/json_text.hpp"

namespace lever::concealed {

std::vector<std::string> CaseFiles::fit_paths() const {
  std::vector<std::string> out;
  for (const auto& r : recordings)
    if (!r.held_out) out.push_back(r.path);
  return out;
}

std::vector<std::string> CaseFiles::holdout_paths() const {
  std::vector<std::string> out;
  for (const auto& r : recordings)
    if (r.held_out) out.push_back(r.path);
  return out;
}

// case.tsv: one record a line, tab separated, the record's kind first.
void write_manifest(const CaseFiles& c) {
  write_file_atomically(c.manifest, [&](std::ostream& out) {
    out.precision(17);
    out << "seed\t" << c.seed << "\ndraws\t" << c.draws << "\nchannels\t" << c.channels << "\nkind\t" << c.truth.kind << "\neffect\t"
        << c.truth.effect << "\ncomponent\t" << c.truth.component << "\nchannel\t" << c.truth.channel
        << "\nin_library\t" << c.truth.in_library << "\nform\t" << c.truth.form << "\nsize\t" << c.truth.size
        << "\nsize_name\t" << c.truth.size_name << "\n";
    for (const auto& [name, value] : c.truth.parameters) out << "parameter\t" << name << "\t" << value << "\n";
    for (const RecordingInfo& r : c.recordings)
      out << "recording\t" << (r.held_out ? "holdout" : "fit") << "\t" << r.cycle << "\t" << r.path << "\t"
          << r.netlist << "\t" << r.soc_start << "\t" << r.t_start << "\t" << r.energy_truth << "\t"
          << r.energy_base << "\t" << r.energy_measured << "\t" << r.energy_effect << "\t" << r.energy_moved << "\n";
  });
}

CaseFiles read_case(const std::string& dir) {
  CaseFiles c;
  c.dir = std::filesystem::absolute(dir).lexically_normal().string();
  c.truth_netlist = c.dir + "/truth.toml";
  c.truth_json = c.dir + "/truth.json";
  c.manifest = c.dir + "/case.tsv";
  std::ifstream in(c.manifest);
  if (!in) throw std::runtime_error("cannot read " + c.manifest);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, '\t');) f.push_back(x);
    if (line.back() == '\t') f.emplace_back();  // an empty last field (no channel)
    if (f.empty()) continue;
    const auto need = [&](std::size_t n) {
      if (f.size() < n) throw std::runtime_error(c.manifest + ": short line: " + line);
    };
    need(2);
    if (f[0] == "seed") c.seed = static_cast<unsigned>(std::stoul(f[1]));
    else if (f[0] == "channels") c.channels = f[1];
    else if (f[0] == "draws") c.draws = std::stoi(f[1]);
    else if (f[0] == "kind") c.truth.kind = f[1];
    else if (f[0] == "in_library") c.truth.in_library = f[1] == "1";
    else if (f[0] == "form") c.truth.form = f[1];
    else if (f[0] == "size") c.truth.size = std::stod(f[1]);
    else if (f[0] == "size_name") c.truth.size_name = f[1];
    else if (f[0] == "effect") c.truth.effect = f[1];
    else if (f[0] == "component") c.truth.component = f[1];
    else if (f[0] == "channel") c.truth.channel = f[1];
    else if (f[0] == "parameter") {
      need(3);
      c.truth.parameters[f[1]] = std::stod(f[2]);
    }
    else if (f[0] == "recording") {
      need(12);
      c.recordings.push_back({f[2], f[3], f[4], f[1] == "holdout", std::stod(f[5]), std::stod(f[6]),
                              std::stod(f[7]), std::stod(f[8]), std::stod(f[9]), std::stod(f[10]),
                              std::stod(f[11])});
    }
  }
  return c;
}

void write_truth_json(const CaseFiles& c) {
  write_file_atomically(c.truth_json, [&](std::ostream& out) {
    out << "{\"kind\": " << json_string(c.truth.kind) << ", \"effect\": " << json_string(c.truth.effect)
        << ", \"component\": " << json_string(c.truth.component) << ", \"channel\": " << json_string(c.truth.channel)
        << ", \"seed\": " << c.seed << ", \"draws\": " << c.draws << ", \"channels\": " << json_string(c.channels)
        << ",\n \"in_library\": " << (c.truth.in_library ? "true" : "false") << ", \"form\": " << json_string(c.truth.form)
        << ", \"size\": " << json_number(c.truth.size) << ", \"size_name\": " << json_string(c.truth.size_name)
        << ",\n \"parameters\": {";
    const char* sep = "";
    for (const auto& [name, value] : c.truth.parameters) {
      out << sep << json_string(name) << ": " << json_number(value);
      sep = ", ";
    }
    out << "},\n \"recordings\": [";
    sep = "\n  ";
    for (const RecordingInfo& r : c.recordings) {
      out << sep << "{\"file\": " << json_string(std::filesystem::path(r.path).filename().string())
          << ", \"cycle\": " << json_string(r.cycle) << ", \"held_out\": " << (r.held_out ? "true" : "false")
          << ", \"SOC_start\": " << json_number(r.soc_start) << ", \"T_start_K\": " << json_number(r.t_start)
          << ", \"battery_energy_MJ\": {\"truth\": " << json_number(r.energy_truth / 1e6)
          << ", \"base\": " << json_number(r.energy_base / 1e6)
          << ", \"measured\": " << json_number(r.energy_measured / 1e6)
          << ", \"effect\": " << json_number(r.energy_effect / 1e6) << ", \"moved\": " << json_number(r.energy_moved / 1e6)
          << "}}";
      sep = ",\n  ";
    }
    out << "]}\n";
  });
}

}  // namespace lever::concealed
