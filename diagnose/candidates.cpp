#include "diagnose/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "core/name_list.hpp"
#include "core/parameter_scope.hpp"

namespace lever::diagnose {
namespace {

// An added load or drag must move the battery energy by at least this much to be named, [%].
constexpr double kEnergyShareFloor = 1.0;
// A resistance factor within this of 1 over the recorded temperatures is calibration too.
constexpr double kResistanceTolerance = 0.10;
constexpr double kGradeFloor = 0.002;          // 0.2 %: ~35 N on the Volt, a quarter of its rolling resistance
constexpr double kOffsetFloorOfRange = 0.002;  // 0.2 % of a channel's range
constexpr double kProfileShareFloor = 0.2;     // a grade profile matters once a fifth of it is taken
constexpr double kGasConstant = 8.314462618;

std::string percent_text(double fraction) {
  char text[64];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * fraction);
  return text;
}

// Immaterial when every relative change value/none - 1 is within `tolerance`.
std::function<std::string(const std::vector<double>&, const EffectSize&)> relative_change(std::vector<double> none,
                                                                                         double tolerance = kParameterTolerance) {
  return [none, tolerance](const std::vector<double>& v, const EffectSize&) -> std::string {
    double largest = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) largest = std::max(largest, std::abs(v[k] / none[k] - 1.0));
    if (largest >= tolerance) return "";
    return "a change of " + percent_text(largest) + ", within the model's " + percent_text(tolerance) +
           " parameter tolerance";
  };
}

// The netlist's parameter_tolerance as the library's scaled parameters take it; `taken` lists
// every parameter that takes one, so that a declaration naming another can say which do.
struct ScaleTolerances {
  const DeclaredTolerances& declared;
  std::vector<std::string> taken;

  // The declared fraction for `instance.parameter` if larger than `otherwise`, else `otherwise`.
  double fraction(const std::string& instance, const std::string& parameter, double otherwise) {
    taken.push_back(instance + "." + parameter);
    return declared.fraction(instance, parameter, otherwise);
  }
  // The declared tolerance as a half-width about `value`; 0 when none is declared.
  double width(const std::string& instance, const std::string& parameter, double value) const {
    return declared.parameter.count(instance + "." + parameter)
               ? declared.fraction(instance, parameter, kParameterTolerance) * std::abs(value)
               : 0.0;
  }
};

std::string energy_share_check(const EffectSize& size) {
  if (std::abs(size.energy_share_pct) >= kEnergyShareFloor) return "";
  char text[96];
  std::snprintf(text, sizeof text, "moves the battery energy by %.2f %%, under %.0f %%", size.energy_share_pct,
                kEnergyShareFloor);
  return text;
}

void set_priors(Candidate& c, const std::vector<double>& widths) {
  for (std::size_t j = 0; j < widths.size(); ++j) c.parameters[j].prior = widths[j];
}

const ComponentType& type_of(const Model& model, const InstanceDecl& instance) {
  const ComponentType* type = model.library.find(instance.type);
  if (!type) throw InputError("unknown component type '" + instance.type + "'", instance.type_where, instance.name);
  return *type;
}

// The instance whose output drives `input` ("body.grade"), if one net joins them.
const InstanceDecl* driver_of(const Model& model, const std::string& input) {
  for (const ConnectionDecl& net : model.netlist.connections) {
    bool has = false;
    for (const PortRefDecl& e : net.ends) has = has || e.path == input;
    if (!has) continue;
    for (const PortRefDecl& e : net.ends) {
      if (e.path == input) continue;
      const std::string name = e.path.substr(0, e.path.find('.'));
      for (const InstanceDecl& i : model.netlist.components)
        if (i.name == name) return &i;
    }
  }
  return nullptr;
}

// An effect that is one parameter of an existing instance off from its value: the physical range,
// the step and the prior's width as fractions of that value; material beyond the tolerance.
Candidate scaled_parameter(const Model& model, ScaleTolerances& declared, const std::string& effect,
                           const std::string& instance, const std::string& parameter, const std::string& unit,
                           const std::string& where, double lower, double upper, double step, double prior) {
  Candidate c;
  c.effect = effect;
  c.component = instance;
  c.where = where;
  const double value = instance_parameter(model, instance, parameter);
  c.parameters = {{parameter, unit, value, lower * value, upper * value, step * value, true}};
  set_priors(c, {prior * value});
  c.edit = [effect, instance, parameter](const std::vector<double>& v) {
    EffectEdit e;
    e.changed.push_back({instance, parameter, v[0], "lever diagnose: " + effect});
    return e;
  };
  c.parameters[0].tolerance = declared.width(instance, parameter, value);
  c.immaterial = relative_change({value}, declared.fraction(instance, parameter, kParameterTolerance));
  return c;
}

void add_motor_drag(const Model& model, const std::string& motor, std::vector<Candidate>& out) {
  Candidate c;
  c.effect = "drag_torque";
  c.component = motor;
  c.where = "on " + motor + "'s shaft";
  c.parameters = {{"c0", "N*m", 0.0, 0.0, 20.0, 1.0},
                  {"c1", "N*m*s/rad", 0.0, 0.0, 0.5, 0.005},
                  {"c2", "N*m*s^2/rad^2", 0.0, 0.0, 1e-3, 1e-5}};
  const std::string name = "fitted_drag_" + motor;
  c.edit = [motor, name](const std::vector<double>& v) {
    EffectEdit e;
    e.added.push_back({name, "DragTorque", {{"c0", v[0]}, {"c1", v[1]}, {"c2", v[2]}},
                       "lever diagnose: drag_torque on " + motor + "'s shaft"});
    e.nets.push_back({name + "_shaft", {motor + ".flange", name + ".flange"}});
    return e;
  };
  // An unmodelled drag on a motor shaft: up to a few N*m, a few hundred W to a kW at speed, as
  // Coulomb drag or a viscous or windage term reaching that at 400-600 rad/s.
  set_priors(c, {2.0, 0.005, 1e-5});
  // Every fit keeps the constant term: a drag is Coulomb-like first (bearings, seals), and left to
  // the subset's BIC it was dropped, c1 taking its place 57-143 % too high.
  c.first_required = true;
  c.immaterial = [](const std::vector<double>&, const EffectSize& s) { return energy_share_check(s); };
  (void)model;
  out.push_back(std::move(c));
}

// The motor's loss map scaled (its level is modelled, not measured): a calibration parameter,
// and an effect of its own when the losses are off by more than the tolerance.
void add_motor_losses(const Model& model, ScaleTolerances& declared, const std::string& motor,
                      std::vector<Candidate>& out) {
  out.push_back(scaled_parameter(model, declared, "loss_map_error", motor, "loss_scale", "", motor + "'s loss map", 0.3,
                                 3.0, 0.1, 0.15));
}

void add_battery_effects(const Model& model, ScaleTolerances& declared, const InstanceDecl& battery,
                         const ComponentType& type, std::vector<Candidate>& out) {
  const std::string b = battery.name;
  {
    Candidate c;
    c.effect = "constant_load";
    c.component = b;
    c.where = "across " + b + "'s terminals";
    c.parameters = {{"P", "W", 0.0, 0.0, 10000.0, 500.0}};
    set_priors(c, {2000.0});
    c.edit = [b](const std::vector<double>& v) {
      EffectEdit e;
      e.added.push_back({"fitted_load", "ConstantLoad", {{"P", v[0]}}, "lever diagnose: constant_load on " + b + "'s bus"});
      e.nets.push_back({"fitted_load_p", {b + ".p", "fitted_load.p"}});
      e.nets.push_back({"fitted_load_n", {b + ".n", "fitted_load.n"}});
      return e;
    };
    c.immaterial = [](const std::vector<double>&, const EffectSize& s) { return energy_share_check(s); };
    out.push_back(std::move(c));
  }
  if (const PortDecl* t = type.find_port("temperature"); t && t->domain == "output") {
    Candidate c;
    c.effect = "thermostatic_load";
    c.component = b;
    c.where = "across " + b + "'s terminals, switched by " + b + ".temperature";
    c.parameters = {{"P_on", "W", 0.0, 0.0, 10000.0, 500.0},
                    {"T_on", "K", 308.15, 233.15, 353.15, 0.25},
                    {"T_off", "K", 303.15, 233.15, 353.15, 0.25}};
    c.switching_thresholds = true;
    c.conditional = true;
    set_priors(c, {3000.0});
    c.edit = [b](const std::vector<double>& v) {
      EffectEdit e;
      e.added.push_back({"fitted_thermostatic", "ThermostaticLoad", {{"P_on", v[0]}, {"T_on", v[1]}, {"T_off", v[2]}},
                         "lever diagnose: thermostatic_load switched by " + b + ".temperature"});
      e.nets.push_back({"fitted_thermostatic_p", {b + ".p", "fitted_thermostatic.p"}});
      e.nets.push_back({"fitted_thermostatic_n", {b + ".n", "fitted_thermostatic.n"}});
      e.nets.push_back({"fitted_thermostatic_T", {b + ".temperature", "fitted_thermostatic.T"}});
      return e;
    };
    c.immaterial = [](const std::vector<double>&, const EffectSize& s) { return energy_share_check(s); };
    out.push_back(std::move(c));
  }
  if (type.find_parameter("r_Ea_extra") && type.find_parameter("r_scale")) {
    Candidate c;
    c.effect = "resistance_temperature";
    c.component = b;
    c.where = b + "'s cell resistance";
    const double scale = instance_parameter(model, b, "r_scale");
    const double ea = instance_parameter(model, b, "r_Ea_extra");
    const double t_ref = instance_parameter(model, b, "r_T_ref");
    c.parameters = {{"r_Ea_extra", "J/mol", ea, 0.0, 80000.0, 10000.0}, {"r_scale", "", scale, 0.3, 4.0, 0.1}};
    c.first_required = true;  // r_scale alone is no temperature effect
    set_priors(c, {30000.0, 0.2 * scale});
    c.parameters[1].calibrates = true;
    c.parameters[1].tolerance = declared.width(b, "r_scale", scale);
    // a resistance level the netlist trusts less than kResistanceTolerance widens it
    const double tolerance = declared.fraction(b, "r_scale", kResistanceTolerance);
    c.edit = [b](const std::vector<double>& v) {
      EffectEdit e;
      e.changed.push_back({b, "r_Ea_extra", v[0], "lever diagnose: resistance_temperature"});
      e.changed.push_back({b, "r_scale", v[1], ""});
      return e;
    };
    c.immaterial = [ea, scale, t_ref, tolerance](const std::vector<double>& v, const EffectSize& s) -> std::string {
      auto factor = [&](double e, double k, double T) { return k * std::exp(e / kGasConstant * (1.0 / T - 1.0 / t_ref)); };
      double largest = 0.0;
      for (double T : {s.coldest_temperature, s.warmest_temperature})
        largest = std::max(largest, std::abs(factor(v[0], v[1], T) / factor(ea, scale, T) - 1.0));
      if (largest >= tolerance) return "";
      return "changes the resistance by at most " + percent_text(largest) + " over the recorded temperatures, within " +
             percent_text(tolerance);
    };
    out.push_back(std::move(c));
  }
  if (type.find_parameter("Q_cell"))
    out.push_back(scaled_parameter(model, declared, "capacity_error", b, "Q_cell", "A*s", b + "'s usable capacity", 0.5,
                                   1.5, 0.1, 0.15));
}

void add_body_effects(const Model& model, ScaleTolerances& declared, const InstanceDecl& body,
                      std::vector<Candidate>& out) {
  const std::string v = body.name;
  out.push_back(scaled_parameter(model, declared, "mass_error", v, "m", "kg", v + "'s mass", 0.6, 1.6, 0.08, 0.15));
  {
    Candidate c;
    c.effect = "road_load_error";
    c.component = v;
    c.where = v + "'s road load";
    const double f0 = instance_parameter(model, v, "F0"), f1 = instance_parameter(model, v, "F1"),
                 f2 = instance_parameter(model, v, "F2");
    c.parameters = {{"F0", "N", f0, 0.3 * f0, 2.5 * f0, 0.1 * f0, true},
                    {"F1", "N*s/m", f1, 0.0, 4.0 * f1 + 10.0, 0.15 * f1 + 0.5, true},
                    {"F2", "N*s^2/m^2", f2, 0.3 * f2, 2.5 * f2, 0.1 * f2, true}};
    set_priors(c, {0.25 * f0, 0.25 * f1 + 0.5, 0.25 * f2});  // coast-down coefficients rarely miss by more
    c.edit = [v](const std::vector<double>& x) {
      EffectEdit e;
      e.changed.push_back({v, "F0", x[0], "lever diagnose: road_load_error"});
      e.changed.push_back({v, "F1", x[1], ""});
      e.changed.push_back({v, "F2", x[2], ""});
      return e;
    };
    // judged on the road-load force at 30, 60 and 100 km/h, the speeds where it is measured
    c.immaterial = [f0, f1, f2](const std::vector<double>& x, const EffectSize&) -> std::string {
      double largest = 0.0;
      for (double kph : {30.0, 60.0, 100.0}) {
        const double s = kph / 3.6;
        largest = std::max(largest, std::abs((x[0] + x[1] * s + x[2] * s * s) / (f0 + f1 * s + f2 * s * s) - 1.0));
      }
      if (largest >= kParameterTolerance) return "";
      return "changes the road-load force by at most " + percent_text(largest) + ", within the model's " +
             percent_text(kParameterTolerance) + " tolerance";
    };
    out.push_back(std::move(c));
  }
  const InstanceDecl* source = driver_of(model, v + ".grade");
  if (source && source->type == "Constant") {
    Candidate c;
    c.effect = "grade";
    c.component = v;
    c.where = "a constant grade under " + v + " (in place of " + source->name + ")";
    c.parameters = {{"grade", "", 0.0, -0.15, 0.15, 0.01}};
    set_priors(c, {0.05});
    const std::string replaced = source->name;
    c.edit = [v, replaced](const std::vector<double>& x) {
      EffectEdit e;
      e.removed.push_back(replaced);
      e.added.push_back({"fitted_grade", "Grade", {{"grade", x[0]}}, "lever diagnose: grade, in place of " + replaced});
      e.nets.push_back({"fitted_grade", {"fitted_grade.y", v + ".grade"}});
      return e;
    };
    c.immaterial = [](const std::vector<double>& x, const EffectSize&) -> std::string {
      if (std::abs(x[0]) >= kGradeFloor) return "";
      return "a grade of " + percent_text(x[0]) + ", under " + percent_text(kGradeFloor);
    };
    out.push_back(std::move(c));
  }
}

// The regeneration the controller asks of the motors: a torque cap, and a power cap above the
// speed where the two meet (a pack that takes less charging power when cold). Set at the motor's
// and the pack's own limits (the i3), neither binds in any braking the model asks for.
void add_regen_limit(const Model& model, const InstanceDecl& limit, std::vector<Candidate>& out) {
  Candidate c;
  c.effect = "regen_limit";
  c.component = limit.name;
  c.where = limit.name + "'s regeneration cap";
  const std::string name = limit.name;
  const double tau = instance_parameter(model, name, "tau_abs"), power = instance_parameter(model, name, "P_max");
  c.parameters = {{"tau_abs", "N*m", tau, 0.05 * tau, 1.5 * tau, 0.1 * tau, true},
                  {"P_max", "W", power, 0.05 * power, 1.5 * power, 0.1 * power, true}};
  set_priors(c, {0.4 * tau, 0.4 * power});
  for (FreeParameter& p : c.parameters) p.cap = true;
  c.edit = [name](const std::vector<double>& x) {
    EffectEdit e;
    e.changed.push_back({name, "tau_abs", x[0], "lever diagnose: regen_limit"});
    e.changed.push_back({name, "P_max", x[1], ""});
    return e;
  };
  c.immaterial = relative_change({tau, power});
  out.push_back(std::move(c));
}

void add_offset(const ChannelRange& channel, const DeclaredTolerances& declared_levels, std::vector<Candidate>& out) {
  Candidate c;
  c.effect = "sensor_offset";
  c.channel = channel.name;
  c.component = channel.name.substr(0, channel.name.find('.'));
  c.where = "in the measured channel " + channel.name;
  const double r = channel.range > 0 ? channel.range : 1.0;
  c.parameters = {{"offset", "", 0.0, -0.1 * r, 0.1 * r, 0.01 * r}};
  set_priors(c, {0.02 * r});
  // A level the netlist does not trust (a proxy cell's open-circuit curve) is calibration:
  // every other candidate is fitted with it free.
  const auto level = declared_levels.level.find(channel.name);
  const double declared = level == declared_levels.level.end() ? 0.0 : level->second;
  if (declared > 0) c.parameters[0].calibrates = true, c.parameters[0].tolerance = declared;
  // An offset smaller than the channel's own noise is a calibration of the sensor, not a fault.
  const double floor = std::max(kOffsetFloorOfRange * r, channel.noise);
  c.immaterial = [r, floor, declared](const std::vector<double>& x, const EffectSize&) -> std::string {
    char text[200];
    if (std::abs(x[0]) < declared) {
      std::snprintf(text, sizeof text, "an offset of %.3g, within the level tolerance the netlist declares for the channel (%.3g)",
                    std::abs(x[0]), declared);
      return text;
    }
    if (std::abs(x[0]) >= floor) return "";
    std::snprintf(text, sizeof text, "an offset of %.3g (%.2f %% of the channel's range), under the larger of its noise and %.1f %% of its range (%.3g)",
                  std::abs(x[0]), 100.0 * std::abs(x[0]) / r, 100.0 * kOffsetFloorOfRange, floor);
    return text;
  };
  out.push_back(std::move(c));
}

// A payload (passengers, luggage) that differs between the fitting recordings: one mass for each,
// applied while that recording is simulated and no other. Held-out recordings carry none (their
// load is unknown), so it passes the held-out gate only as an effect inactive there.
void add_payload(const Model& model, const InstanceDecl& body, const std::vector<std::string>& recordings,
                 bool held_out, std::vector<Candidate>& out) {
  // One recording and none held out: a payload is the mass_error. Held out, they differ: the
  // mass_error claims every trip, the payload this one.
  if (recordings.size() < 2 && !held_out) return;
  const std::string v = body.name;
  const double m = instance_parameter(model, v, "m");
  Candidate c;
  c.effect = "payload";
  c.component = v;
  c.where = "in the load " + v + " carries";
  c.per_recording = true;
  c.conditional = true;
  for (const std::string& r : recordings)
    c.parameters.push_back({"m_extra[" + std::filesystem::path(r).filename().string() + "]", "kg", 0.0, -150.0, 500.0, 50.0});
  set_priors(c, std::vector<double>(recordings.size(), 150.0));  // two adults and their luggage
  c.edit = [v, m, recordings](const std::vector<double>& x) {
    EffectEdit e;
    for (std::size_t k = 0; k < recordings.size(); ++k)
      e.changed.push_back({v, "m", m + x[k], "lever diagnose: payload, fitted per recording", recordings[k]});
    return e;
  };
  c.immaterial = [m](const std::vector<double>& x, const EffectSize&) -> std::string {
    double largest = 0.0;
    for (double dm : x) largest = std::max(largest, std::abs(dm) / m);
    if (largest >= kParameterTolerance) return "";
    return "a payload of at most " + percent_text(largest) + " of the mass, within the model's " +
           percent_text(kParameterTolerance) + " parameter tolerance";
  };
  out.push_back(std::move(c));
}

bool has_context(const std::vector<std::string>& context, const std::string& name) {
  return std::find(context.begin(), context.end(), name) != context.end();
}

// The grade of the recorded elevation in place of the Constant that drives the body's grade: per
// fitting recording, the share of its recorded profile the road had (1: all of it). Per recording,
// because how well a log's elevation follows the road is the log's: a map's elevation can follow
// the hills of one trip and wander by a metre or two on a flat one, and a held-out recording
// whose elevation wanders would refute hills that are real. The held-out recordings, and any
// fitting recording left at 0, keep the flat road.
void add_grade_profile(const Model& model, const InstanceDecl& body, const std::vector<std::string>& recordings,
                       std::vector<Candidate>& out) {
  const std::string v = body.name;
  const InstanceDecl* source = driver_of(model, v + ".grade");
  if (!source || source->type != "Constant") return;
  Candidate c;
  c.effect = "grade_profile";
  c.component = v;
  c.where = "in how far their recorded elevation is the road's, under " + v;
  c.per_recording = true;
  c.conditional = true;  // a flat road neither confirms nor refutes it
  for (const std::string& r : recordings)
    c.parameters.push_back({"scale[" + std::filesystem::path(r).filename().string() + "]", "", 0.0, 0.0, 1.5, 0.25});
  set_priors(c, std::vector<double>(recordings.size(), 1.0));
  const std::string replaced = source->name;
  c.edit = [v, replaced, recordings](const std::vector<double>& x) {
    EffectEdit e;
    e.removed.push_back(replaced);
    AddedInstance grade{"fitted_grade_profile", "ElevationGrade", {{"scale", 0.0}},
                        "lever diagnose: grade_profile, from the recording's elevation, in place of " + replaced +
                            " (scale 0: a flat road, but while simulating the recordings named at the top)",
                        {{"channel", kElevationChannel}}};
    e.added.push_back(grade);
    for (std::size_t k = 0; k < recordings.size(); ++k)
      e.changed.push_back({"fitted_grade_profile", "scale", x[k], "lever diagnose: grade_profile, fitted per recording", recordings[k]});
    e.nets.push_back({"fitted_grade_profile", {"fitted_grade_profile.y", v + ".grade"}});
    e.nets.push_back({"fitted_grade_profile_v", {v + ".speed", "fitted_grade_profile.v"}});
    return e;
  };
  c.immaterial = [](const std::vector<double>& x, const EffectSize&) -> std::string {
    const double largest = x.empty() ? 0.0 : *std::max_element(x.begin(), x.end());
    if (largest >= kProfileShareFloor) return "";
    return "takes at most " + percent_text(largest) + " of the recorded elevation, under " + percent_text(kProfileShareFloor);
  };
  out.push_back(std::move(c));
}

// A load set by the recorded ambient temperature (cabin heating below AmbientLoad's T_heat, air
// conditioning above its T_cool, nothing between), across the pack's terminals.
void add_ambient_load(const InstanceDecl& battery, std::vector<Candidate>& out) {
  const std::string b = battery.name;
  Candidate c;
  c.effect = "ambient_load";
  c.component = b;
  c.where = "across " + b + "'s terminals, set by the recorded ambient temperature";
  // Up to 1000 W/K: a cabin loses 100-200 W/K in steady state, but a short trip also warms (or
  // cools) the cabin's own mass, about 100 kJ/K over its first minutes, and the sun's load on an
  // air conditioning does not scale with the temperature difference at all: 3 kW of heating at
  // 12 C, or 800 W of cooling at 25.6 C, is 500 W/K. Pinned at a bound the effect would fail.
  c.parameters = {{"G_heat", "W/K", 0.0, 0.0, 1000.0, 20.0}, {"G_cool", "W/K", 0.0, 0.0, 1000.0, 20.0}};
  set_priors(c, {150.0, 150.0});
  c.conditional = true;
  c.edit = [b](const std::vector<double>& x) {
    EffectEdit e;
    e.added.push_back({"fitted_ambient_T", "RecordedSignal", {}, "lever diagnose: ambient_load, the recording's ambient temperature",
                       {{"channel", kAmbientChannel}}});
    e.added.push_back({"fitted_ambient_load", "AmbientLoad", {{"G_heat", x[0]}, {"G_cool", x[1]}},
                       "lever diagnose: ambient_load on " + b + "'s bus"});
    e.nets.push_back({"fitted_ambient_load_p", {b + ".p", "fitted_ambient_load.p"}});
    e.nets.push_back({"fitted_ambient_load_n", {b + ".n", "fitted_ambient_load.n"}});
    e.nets.push_back({"fitted_ambient_T", {"fitted_ambient_T.y", "fitted_ambient_load.T"}});
    return e;
  };
  c.immaterial = [](const std::vector<double>&, const EffectSize& s) { return energy_share_check(s); };
  out.push_back(std::move(c));
}

}  // namespace

double instance_parameter(const Model& model, const std::string& instance, const std::string& parameter) {
  for (const InstanceDecl& i : model.netlist.components) {
    if (i.name != instance) continue;
    const ComponentType& type = type_of(model, i);
    ExprPool pool;
    ComponentType root;
    root.name = "netlist";
    InstanceDecl root_instance;
    ParameterScope root_scope(root, root_instance, "", nullptr, pool);
    ParameterScope scope(type, i, instance, &root_scope, pool);
    return scope.number(parameter, i.where);
  }
  throw InputError("no instance '" + instance + "' in the model");
}

std::vector<Candidate> candidate_library(const Model& model, const std::vector<ChannelRange>& offset_channels,
                                         const std::vector<std::string>& context,
                                         const std::vector<std::string>& recordings, bool held_out,
                                         const DeclaredTolerances& declared) {
  std::vector<Candidate> out;
  ScaleTolerances scales{declared, {}};
  for (const InstanceDecl& i : model.netlist.components)
    if (i.type == "MotorGenerator") add_motor_drag(model, i.name, out), add_motor_losses(model, scales, i.name, out);
  for (const InstanceDecl& i : model.netlist.components) {
    const ComponentType& type = type_of(model, i);
    if (i.type == "BatteryPack") add_battery_effects(model, scales, i, type, out);
    if (i.type == "VehicleBody") add_body_effects(model, scales, i, out), add_payload(model, i, recordings, held_out, out);
    if (i.type == "VehicleBody" && has_context(context, kElevationChannel)) add_grade_profile(model, i, recordings, out);
    if (i.type == "BatteryPack" && has_context(context, kAmbientChannel)) add_ambient_load(i, out);
    if (i.type == "RegenLimit") add_regen_limit(model, i, out);
  }
  for (const ChannelRange& c : offset_channels) add_offset(c, declared, out);
  // a declared tolerance must name a parameter whose calibration and materiality take it: the
  // scales (the road load's three coefficients and the regeneration caps are judged otherwise)
  for (const auto& [key, fraction] : declared.parameter)
    if (std::find(scales.taken.begin(), scales.taken.end(), key) == scales.taken.end())
      throw InputError("[diagnose] parameter_tolerance: lever diagnose does not calibrate '" + key +
                           "' by its scale (it does: " + name_list(scales.taken) + ")",
                       declared.where.at(key), key.substr(0, key.find('.')));
  return out;
}

}  // namespace lever::diagnose
