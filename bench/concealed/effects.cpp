#include "bench/concealed/effects.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include "core/number_text.hpp"

namespace lever::concealed {
namespace {

// The base's values: models/volt_ev.toml, else the component defaults (components/vehicle.toml,
// battery_pack.toml, machines.toml, volt_drive.toml), in SI.
constexpr double kMass = 1757.7;
constexpr double kF0 = 143.46;
constexpr double kF1 = 1.1461 * 3.6;         // 1.1461 N/(km/h)
constexpr double kF2 = 0.01185 * 3.6 * 3.6;  // 0.01185 N/(km/h)^2
constexpr double kQcell = 26 * 3600.0;       // 26 Ah
constexpr double kRegenTau = 1757.7 * 0.084 * 9.80665 * 0.316;
constexpr double kCelsius = 273.15;
constexpr double kDragSpeed = 400;  // rad/s: a drag's size is its torque here (MGB at 62 km/h)

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
bool coin(std::mt19937& rng) { return std::bernoulli_distribution(0.5)(rng); }
double sign(std::mt19937& rng) { return coin(rng) ? 1.0 : -1.0; }

const std::map<std::string, SizeRange>& ranges() {
  static const std::map<std::string, SizeRange> r{
      {"drag_torque", {"tau at 400 rad/s [N*m]", 0.1, 3}},
      {"constant_load", {"P [W]", 30, 1500}},
      {"thermostatic_load", {"P_on [W]", 50, 3000}},
      {"resistance_temperature", {"r_Ea_extra [kJ/mol]", 2, 12}},
      {"capacity_error", {"dQ_cell [%]", 1, 20}},
      {"mass_error", {"dm [kg]", 20, 300}},
      {"road_load_error", {"dF/F [%]", 0.7, 30}},
      {"grade", {"grade [%]", 0.01, 2}},
      {"regen_limit", {"tau_abs cut [%]", 5, 60}},
      {"regen_power_limit", {"P_max [kW]", 6, 30, false}},
      {"sensor_offset_current", {"offset [A]", 0.1, 4}},
      {"sensor_offset_voltage", {"offset [V]", 0.3, 6}},
      {"loss_map_error", {"dloss_scale [%]", 3, 40}},
      {"duty_cycled_load", {"P_on [W]", 60, 3000}},
      {"cubic_drag", {"tau at 400 rad/s [N*m]", 0.03, 1}},
  };
  return r;
}

// Accumulates the TOML fragment and the truth's parameters.
struct Builder {
  Effect e;
  void instance(const std::string& name, const std::string& type = "") {
    e.netlist += "\n[components." + name + "]\n";
    if (!type.empty()) e.netlist += "type = \"" + type + "\"\n";
  }
  // Writes key = value in the current section; `truth_name` "" keeps it out of the truth.
  void set(const std::string& key, double value, const std::string& truth_name) {
    e.netlist += key + " = " + number_text(value) + "\n";
    if (!truth_name.empty()) e.truth.parameters[truth_name] = value;
  }
  void nets(const std::string& text) { e.netlist += "\n[connections]\n" + text; }
  // An instance `name` with pins p, n across the pack's terminals, beside what the Volt has there.
  void on_dc_bus(const std::string& name, const std::string& extra = "") {
    nets("dc_plus = [\"battery.p\", \"mga.p\", \"mgb.p\", \"aux_pump.p\", \"" + name + ".p\"]\n"
         "dc_minus = [\"battery.n\", \"mga.n\", \"mgb.n\", \"aux_pump.n\", \"ground.p\", \"" + name + ".n\"]\n" + extra);
  }
  void on_mgb_shaft(const std::string& name) {
    nets("mgb_shaft = [\"mgb.flange\", \"pg2.sun\", \"" + name + ".flange\"]\n");
  }
};

}  // namespace

const std::vector<std::string>& library_kinds() {
  static const std::vector<std::string> names{
      "drag_torque", "constant_load", "thermostatic_load", "resistance_temperature", "capacity_error",
      "mass_error", "road_load_error", "grade", "regen_limit", "regen_power_limit", "sensor_offset_current",
      "sensor_offset_voltage", "loss_map_error"};
  return names;
}

const std::vector<std::string>& outside_kinds() {
  static const std::vector<std::string> names{"duty_cycled_load", "cubic_drag"};
  return names;
}

const std::vector<std::string>& kind_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = library_kinds();
    all.insert(all.end(), outside_kinds().begin(), outside_kinds().end());
    return all;
  }();
  return names;
}

const std::vector<std::string>& template_names() {
  static const std::vector<std::string> names{
      "drag_torque", "constant_load", "thermostatic_load", "grade", "sensor_offset", "resistance_temperature",
      "capacity_error", "mass_error", "road_load_error", "regen_limit", "loss_map_error", "grade_profile",
      "ambient_load", "payload"};
  return names;
}

const SizeRange& size_range(const std::string& kind) {
  const auto it = ranges().find(kind);
  if (it == ranges().end()) throw std::runtime_error("unknown effect '" + kind + "' (expected null or a kind)");
  return it->second;
}

double log_uniform(std::mt19937& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

Effect draw_effect(const std::string& kind, std::mt19937& rng, std::optional<double> size) {
  Builder b;
  Truth& t = b.e.truth;
  t.kind = kind;
  t.effect = kind;
  if (kind == "null") {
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
    t.form = "no effect: 1-3 % errors in the model's own parameters";
    return b.e;
  }
  const SizeRange& range = size_range(kind);
  t.size_name = range.name;
  t.size = log_uniform(rng, range.lo, range.hi);
  if (size) t.size = *size;
  const double s = t.size;
  if (kind == "drag_torque") {
    t.component = "mgb";
    const double viscous = uniform(rng, 0.1, 0.6);  // share of the torque at kDragSpeed that grows with w
    b.instance("truth_drag", "DragTorque");
    b.set("c0", s * (1 - viscous), "c0");
    b.set("c1", s * viscous / kDragSpeed, "c1");
    b.set("c2", 0, "");
    b.on_mgb_shaft("truth_drag");
    b.e.power_signal = "truth_drag.P_loss";
    t.form = "tau = c0*tanh(w/w_eps) + c1*w on mgb's shaft";
  } else if (kind == "constant_load") {
    t.component = "battery";
    b.instance("truth_load", "ConstantLoad");
    b.set("P", s, "P");
    b.on_dc_bus("truth_load");
    b.e.power_signal = "truth_load.P_elec";
    t.form = "a constant load across the pack";
  } else if (kind == "thermostatic_load") {
    t.component = "battery";
    b.instance("truth_thermo", "ThermostaticLoad");
    b.set("P_on", s, "P_on");
    const double t_on = kCelsius + uniform(rng, 30, 34);
    b.set("T_on", t_on, "T_on");
    b.set("T_off", t_on - uniform(rng, 1, 3), "T_off");
    b.on_dc_bus("truth_thermo", "pack_temperature = [\"battery.temperature\", \"truth_thermo.T\"]\n");
    b.e.power_signal = "truth_thermo.P_elec";
    b.e.energy_signal = "truth_thermo.E_elec";
    t.form = "a load across the pack switched by its temperature";
  } else if (kind == "resistance_temperature") {
    t.component = "battery";
    b.instance("battery");
    b.set("r_Ea_extra", s * 1000, "r_Ea_extra");
    t.form = "the pack's resistance growing in the cold";
  } else if (kind == "capacity_error") {
    t.component = "battery";
    b.instance("battery");
    b.set("Q_cell", kQcell * (1 + sign(rng) * s / 100), "Q_cell");
    t.form = "the pack's capacity off";
  } else if (kind == "mass_error") {
    t.component = "body";
    b.instance("body");
    b.set("m", kMass + (coin(rng) ? s : -std::min(s, 200.0)), "m");
    t.form = "the car's mass off";
  } else if (kind == "road_load_error") {
    t.component = "body";
    b.instance("body");
    // One direction for the three, so the errors add rather than cancel over a cycle.
    const double direction = sign(rng);
    for (auto [key, base] : {std::pair{"F0", kF0}, {"F1", kF1}, {"F2", kF2}})
      b.set(key, base * (1 + direction * s / 100 * uniform(rng, 0.6, 1.4)), key);
    t.form = "the road load F0 + F1*v + F2*v^2 off";
  } else if (kind == "grade") {
    t.component = "body";
    b.instance("flat", "Grade");
    b.set("grade", sign(rng) * s / 100, "grade");
    t.form = "a constant grade";
  } else if (kind == "regen_limit") {
    t.effect = "regen_limit";
    t.component = "regen_limit";
    b.instance("regen_limit");
    b.set("tau_abs", kRegenTau * (1 - s / 100), "tau_abs");
    t.form = "a lower regenerative torque cap";
  } else if (kind == "regen_power_limit") {
    t.effect = "regen_limit";
    t.component = "regen_limit";
    b.instance("regen_limit");
    b.set("P_max", s * 1000, "P_max");
    t.form = "a regenerative braking power cap";
  } else if (kind == "sensor_offset_current" || kind == "sensor_offset_voltage") {
    t.effect = "sensor_offset";
    t.component = "battery";
    t.channel = kind == "sensor_offset_current" ? "battery.i" : "battery.v";
    b.e.offset = sign(rng) * s;
    t.parameters["offset"] = b.e.offset;
    t.form = "an offset on " + t.channel;
  } else if (kind == "loss_map_error") {
    t.component = "mgb";
    b.instance("mgb");
    b.set("loss_scale", 1 + sign(rng) * s / 100, "loss_scale");
    t.form = "mgb's loss map off in level";
  } else if (kind == "duty_cycled_load") {
    t.in_library = false;
    t.component = "battery";
    b.instance("truth_duty", "TruthDutyCycledLoad");
    b.set("P_on", s, "P_on");
    const double period = uniform(rng, 20, 120);
    b.set("period", period, "period");
    b.set("duty", uniform(rng, 0.2, 0.6), "duty");
    b.set("phase", uniform(rng, 0, period), "phase");
    b.on_dc_bus("truth_duty");
    b.e.power_signal = "truth_duty.P_elec";
    b.e.energy_signal = "truth_duty.E_elec";
    t.form = "a load across the pack switched on and off by the clock";
  } else if (kind == "cubic_drag") {
    t.in_library = false;
    t.component = "mgb";
    b.instance("truth_cubic", "TruthCubicDrag");
    b.set("k", s / std::pow(kDragSpeed, 3), "k");
    b.on_mgb_shaft("truth_cubic");
    b.e.power_signal = "truth_cubic.P_loss";
    b.e.energy_signal = "truth_cubic.E_loss";
    t.form = "a drag on mgb's shaft growing as w^3";
  }
  return b.e;
}

Conditions draw_conditions(const Truth& truth, std::size_t index, std::mt19937& rng) {
  Conditions c;
  c.soc = uniform(rng, 0.4, 0.92);
  double lo = 2, hi = 35;
  if (truth.kind == "thermostatic_load") {
    // Hot, around the thresholds. A cycle warms the pack by only 0.5 (UDDS) to 2 K (US06), so the
    // first recording starts just below T_on, to cross it: a load on throughout would look constant.
    lo = 29, hi = 36;
    if (index == 0) hi = truth.parameters.at("T_on") - kCelsius - 0.05, lo = hi - 0.3;
  }
  if (truth.kind == "resistance_temperature") {
    // Every other recording cold, where the extra resistance shows.
    if (index % 2 == 0) lo = -5, hi = 5;
    else lo = 15, hi = 30;
  }
  c.temperature = kCelsius + uniform(rng, lo, hi);
  return c;
}

}  // namespace lever::concealed
