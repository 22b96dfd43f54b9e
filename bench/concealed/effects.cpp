#include "bench/concealed/effects.hpp"

#include <stdexcept>

#include "core/number_text.hpp"

namespace lever::concealed {
namespace {

// The base's values: models/volt_ev.toml, else the component defaults (components/vehicle.toml,
// battery_pack.toml, machines.toml), in SI.
constexpr double kMass = 1757.7;
constexpr double kF0 = 143.46;
constexpr double kF1 = 1.1461 * 3.6;         // 1.1461 N/(km/h)
constexpr double kF2 = 0.01185 * 3.6 * 3.6;  // 0.01185 N/(km/h)^2
constexpr double kQcell = 26 * 3600.0;       // 26 Ah
constexpr double kRegenTau = 1757.7 * 0.084 * 9.80665 * 0.316;
constexpr double kCelsius = 273.15;

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
bool coin(std::mt19937& rng) { return std::bernoulli_distribution(0.5)(rng); }
double sign(std::mt19937& rng) { return coin(rng) ? 1.0 : -1.0; }
// A factor above 1 in [up_lo, up_hi] or below 1 in [down_lo, down_hi], chosen by `up`.
double factor(std::mt19937& rng, bool up, double up_lo, double up_hi, double down_lo, double down_hi) {
  return up ? uniform(rng, up_lo, up_hi) : uniform(rng, down_lo, down_hi);
}

// Accumulates the TOML fragment and the truth's parameters.
struct Builder {
  Effect e;
  std::string section;
  void instance(const std::string& name, const std::string& type = "") {
    e.netlist += "\n[components." + name + "]\n";
    if (!type.empty()) e.netlist += "type = \"" + type + "\"\n";
    section = name;
  }
  // Writes key = value in the current section; `truth_name` "" keeps it out of the truth.
  void set(const std::string& key, double value, const std::string& truth_name) {
    e.netlist += key + " = " + number_text(value) + "\n";
    if (!truth_name.empty()) e.truth.parameters[truth_name] = value;
  }
  void nets(const std::string& text) { e.netlist += "\n[connections]\n" + text; }
};

}  // namespace

const std::vector<std::string>& effect_names() {
  static const std::vector<std::string> names{"drag_torque", "constant_load", "thermostatic_load",
                                              "resistance_temperature", "capacity_error", "mass_error",
                                              "road_load_error", "grade", "regen_limit", "sensor_offset"};
  return names;
}

Effect draw_effect(const std::string& name, std::mt19937& rng) {
  Builder b;
  Truth& t = b.e.truth;
  t.effect = name;
  if (name == "drag_torque") {
    t.component = "mgb";
    b.instance("truth_drag", "DragTorque");
    b.set("c0", uniform(rng, 0.5, 2.5), "c0");
    b.set("c1", uniform(rng, 0, 0.004), "c1");
    b.set("c2", 0, "c2");
    b.nets("mgb_shaft = [\"mgb.flange\", \"pg2.sun\", \"truth_drag.flange\"]\n");
  } else if (name == "constant_load") {
    t.component = "battery";
    b.instance("truth_load", "ConstantLoad");
    b.set("P", uniform(rng, 300, 1500), "P");
    b.nets("dc_plus = [\"battery.p\", \"mga.p\", \"mgb.p\", \"aux_pump.p\", \"truth_load.p\"]\n"
           "dc_minus = [\"battery.n\", \"mga.n\", \"mgb.n\", \"aux_pump.n\", \"ground.p\", \"truth_load.n\"]\n");
  } else if (name == "thermostatic_load") {
    t.component = "battery";
    b.instance("truth_thermo", "ThermostaticLoad");
    b.set("P_on", uniform(rng, 1000, 3000), "P_on");
    const double t_on = kCelsius + uniform(rng, 30, 34);
    b.set("T_on", t_on, "T_on");
    b.set("T_off", t_on - uniform(rng, 1, 3), "T_off");
    b.nets("dc_plus = [\"battery.p\", \"mga.p\", \"mgb.p\", \"aux_pump.p\", \"truth_thermo.p\"]\n"
           "dc_minus = [\"battery.n\", \"mga.n\", \"mgb.n\", \"aux_pump.n\", \"ground.p\", \"truth_thermo.n\"]\n"
           "pack_temperature = [\"battery.temperature\", \"truth_thermo.T\"]\n");
  } else if (name == "resistance_temperature") {
    t.component = "battery";
    b.instance("battery");
    b.set("r_Ea_extra", uniform(rng, 15000, 40000), "r_Ea_extra");
  } else if (name == "capacity_error") {
    t.component = "battery";
    b.instance("battery");
    b.set("Q_cell", kQcell * factor(rng, coin(rng), 1.08, 1.2, 0.8, 0.92), "Q_cell");
  } else if (name == "mass_error") {
    t.component = "body";
    b.instance("body");
    b.set("m", kMass + (coin(rng) ? uniform(rng, 100, 300) : -uniform(rng, 100, 200)), "m");
  } else if (name == "road_load_error") {
    t.component = "body";
    b.instance("body");
    // One direction for the three, so the errors add rather than cancel over a cycle.
    const bool up = coin(rng);
    for (auto [key, base] : {std::pair{"F0", kF0}, {"F1", kF1}, {"F2", kF2}})
      b.set(key, base * factor(rng, up, 1.1, 1.3, 0.75, 0.9), key);
  } else if (name == "grade") {
    t.component = "body";
    b.instance("flat", "Grade");
    const double magnitude = uniform(rng, 0.005, 0.02);
    b.set("grade", sign(rng) * magnitude, "grade");
  } else if (name == "regen_limit") {
    t.component = "regen_limit";
    b.instance("regen_limit");
    b.set("tau_abs", kRegenTau * uniform(rng, 0.4, 0.7), "tau_abs");
  } else if (name == "sensor_offset") {
    t.component = "battery";
    const bool current = coin(rng);
    t.channel = current ? "battery.i" : "battery.v";
    const double magnitude = current ? uniform(rng, 1, 4) : uniform(rng, 2, 6);
    b.e.offset = sign(rng) * magnitude;
    t.parameters["offset"] = b.e.offset;
  } else if (name == "null") {
    t.effect = "none";
    const auto perturbed = [&](double base) { return base * (1 + sign(rng) * uniform(rng, 0.01, 0.03)); };
    b.instance("body");
    b.set("m", perturbed(kMass), "body.m");
    b.set("F0", perturbed(kF0), "body.F0");
    b.set("F1", perturbed(kF1), "body.F1");
    b.set("F2", perturbed(kF2), "body.F2");
    b.instance("battery");
    b.set("r_scale", perturbed(1.0), "battery.r_scale");
    b.set("Q_cell", perturbed(kQcell), "battery.Q_cell");
    b.instance("mgb");
    b.set("loss_scale", perturbed(1.0), "mgb.loss_scale");
  } else {
    throw std::runtime_error("unknown effect '" + name + "' (expected null or one of the library's)");
  }
  return b.e;
}

Conditions draw_conditions(const Truth& truth, std::size_t index, std::mt19937& rng) {
  Conditions c;
  c.soc = uniform(rng, 0.55, 0.9);
  double lo = 5, hi = 30;
  if (truth.effect == "thermostatic_load") {
    // Hot, around the thresholds. A cycle warms the pack by only 0.5 (UDDS) to 2 K (US06), so the
    // first recording starts just below T_on, to cross it: a load on throughout would look constant.
    lo = 29, hi = 36;
    if (index == 0) hi = truth.parameters.at("T_on") - kCelsius - 0.05, lo = hi - 0.3;
  }
  if (truth.effect == "resistance_temperature") {
    // Every other recording cold, where the extra resistance shows.
    if (index % 2 == 0) lo = -10, hi = 5;
    else lo = 15, hi = 30;
  }
  c.temperature = kCelsius + uniform(rng, lo, hi);
  return c;
}

}  // namespace lever::concealed
