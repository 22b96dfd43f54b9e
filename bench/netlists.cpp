#include "bench/netlists.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace lever::bench {
namespace {

// Every generated model runs 1 s with 100 output rows: enough to see the dynamics, too few for
// output to cost anything next to the integration.
constexpr const char* kSettings =
    "[settings]\n"
    "stop_time = 1.0\n"
    "interval = 0.01\n"
    "rtol = 1e-6\n\n";

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string header(const std::string& name) { return "[model]\nname = \"" + name + "\"\n\n" + kSettings; }

std::string component(const std::string& instance, const std::string& type, const std::string& parameters = "") {
  return "[components." + instance + "]\ntype = \"" + type + "\"\n" + parameters + "\n";
}

std::string indexed(const char* prefix, int k) { return prefix + std::to_string(k); }

// A quoted connector reference for a connection list: pin("r", 3, "n") is "r3.n" in quotes.
std::string pin(const char* prefix, int k, const char* port) { return "\"" + indexed(prefix, k) + "." + port + "\""; }

void require_sections(int sections, int minimum, const char* generator) {
  if (sections < minimum)
    throw std::invalid_argument(std::string(generator) + ": needs at least " + std::to_string(minimum) +
                                " sections, got " + std::to_string(sections));
}

}  // namespace

GeneratedNetlist rc_ladder(int sections) {
  require_sections(sections, 1, "rc_ladder");
  const double resistance = 1e3 / sections, capacitance = 1e-3 / sections;
  GeneratedNetlist out;
  out.name = "rc_ladder_" + std::to_string(sections);
  out.signals = "c1.v," + indexed("c", sections) + ".v";
  std::string& t = out.toml;
  t = header(out.name);
  t += component("sine", "Sine", "amplitude = 1.0\nf = 1.0\n");
  t += component("source", "SignalVoltage");
  t += component("ground", "Ground");
  for (int k = 1; k <= sections; ++k) {
    t += component(indexed("r", k), "Resistor", "R = " + number(resistance) + "\n");
    t += component(indexed("c", k), "Capacitor", "C = " + number(capacitance) + "\n");
  }
  t += "[connections]\n";
  t += "command = [\"sine.y\", \"source.v_ref\"]\n";
  t += "input = [\"source.p\", \"r1.p\"]\n";
  for (int k = 1; k <= sections; ++k) {
    t += indexed("node", k) + " = [" + pin("r", k, "n") + ", " + pin("c", k, "p");
    if (k < sections) t += ", " + pin("r", k + 1, "p");
    t += "]\n";
  }
  t += "gnd = [\"ground.p\", \"source.n\"";
  for (int k = 1; k <= sections; ++k) t += ", " + pin("c", k, "n");
  t += "]\n";
  return out;
}

GeneratedNetlist inertia_chain(int sections) {
  require_sections(sections, 2, "inertia_chain");
  const int springs = sections - 1;
  // Springs in series: each is `springs` times stiffer than the total. Damping proportional to
  // stiffness (d/c = 5 ms) damps the first mode lightly and the fast, fine-grained ones heavily.
  const double inertia = 1.0 / sections, stiffness = 40.0 * springs, damping = 5e-3 * stiffness;
  GeneratedNetlist out;
  out.name = "inertia_chain_" + std::to_string(sections);
  out.signals = "inertia1.w," + indexed("inertia", sections) + ".w";
  std::string& t = out.toml;
  t = header(out.name);
  t += component("sine", "Sine", "amplitude = 1.0\nf = 1.0\n");
  t += component("torque", "TorqueSource");
  t += component("fixed", "Fixed");
  t += component("bearing", "Damper", "d = 1.0\n");
  for (int k = 1; k <= sections; ++k) t += component(indexed("inertia", k), "Inertia", "J = " + number(inertia) + "\n");
  for (int k = 1; k <= springs; ++k)
    t += component(indexed("spring", k), "SpringDamper", "c = " + number(stiffness) + "\nd = " + number(damping) + "\n");
  t += "[connections]\n";
  t += "command = [\"sine.y\", \"torque.tau\"]\n";
  t += "drive = [\"torque.flange\", \"inertia1.a\"]\n";
  for (int k = 1; k <= springs; ++k) {
    t += indexed("shaft", k) + " = [" + pin("inertia", k, "b") + ", " + pin("spring", k, "a") + "]\n";
    t += indexed("hub", k + 1) + " = [" + pin("spring", k, "b") + ", " + pin("inertia", k + 1, "a") + "]\n";
  }
  t += "end = [" + pin("inertia", sections, "b") + ", \"bearing.a\"]\n";
  t += "housing = [\"bearing.b\", \"fixed.flange\"]\n";
  return out;
}

std::filesystem::path write_netlist(const GeneratedNetlist& netlist, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (netlist.name + ".toml");
  std::ofstream file(path);
  file << netlist.toml;
  if (!file.flush()) throw std::runtime_error("cannot write benchmark netlist " + path.string());
  return path;
}

}  // namespace lever::bench
