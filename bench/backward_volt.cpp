#include "bench/backward_volt.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "core/drive_cycle.hpp"
#include "core/expr.hpp"
#include "core/library.hpp"
#include "core/netlist.hpp"
#include "core/parameter_scope.hpp"

namespace lever::bench {
namespace {

// Parameter values of the netlist's top-level instances, evaluated as flattening evaluates them
// (overrides, defaults, units, expressions), so the numbers are the forward model's own.
class InstanceParameters {
 public:
  InstanceParameters(const Netlist& netlist, const Library& library)
      : netlist_(netlist), library_(library), root_scope_(root_type_, root_instance_, "", nullptr, pool_) {
    root_type_.name = "netlist";
  }

  double number(const std::string& instance, const std::string& name) {
    return scope(instance).number(name, SourceLoc{netlist_.file, 0, 0});
  }

  // A file parameter as a path: relative names resolve from where the value was written.
  std::string file(const std::string& instance, const std::string& name) {
    std::string base_dir;
    const std::string text = scope(instance).text(name, SourceLoc{netlist_.file, 0, 0}, &base_dir);
    std::filesystem::path path(text);
    if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
    return path.string();
  }

  std::string text(const std::string& instance, const std::string& name) {
    return scope(instance).text(name, SourceLoc{netlist_.file, 0, 0});
  }

  // Each instance must exist and be of the type the evaluation models.
  void expect_type(const std::string& instance, const std::string& type) {
    if (find(instance).type != type)
      throw InputError("backward evaluation: instance '" + instance + "' is a " + find(instance).type + ", not a " +
                           type,
                       SourceLoc{netlist_.file, 0, 0});
  }

 private:
  const InstanceDecl& find(const std::string& instance) const {
    for (const InstanceDecl& decl : netlist_.components)
      if (decl.name == instance) return decl;
    throw InputError("backward evaluation: the netlist has no instance '" + instance + "'",
                     SourceLoc{netlist_.file, 0, 0});
  }

  const ParameterScope& scope(const std::string& instance) {
    auto it = scopes_.find(instance);
    if (it != scopes_.end()) return *it->second;
    const InstanceDecl& decl = find(instance);
    const ComponentType* type = library_.find(decl.type);
    if (!type) throw InputError("unknown component type '" + decl.type + "'", decl.type_where, instance);
    auto scope = std::make_unique<ParameterScope>(*type, decl, instance, &root_scope_, pool_);
    return *scopes_.emplace(instance, std::move(scope)).first->second;
  }

  const Netlist& netlist_;
  const Library& library_;
  ExprPool pool_;
  ComponentType root_type_;
  InstanceDecl root_instance_;
  ParameterScope root_scope_;
  std::map<std::string, std::unique_ptr<ParameterScope>> scopes_;
};

VoltParameters read_parameters(InstanceParameters& in) {
  for (const auto& [instance, type] :
       std::map<std::string, std::string>{{"body", "VehicleBody"}, {"wheel", "IdealRollingWheel"}, {"axle", "Inertia"},
                                          {"flat", "Constant"}, {"final_drive", "IdealGear"},
                                          {"pg1", "IdealPlanetary"}, {"pg2", "IdealPlanetary"},
                                          {"spin_loss", "SpinLoss"}, {"mga", "MotorGenerator"},
                                          {"mgb", "MotorGenerator"}, {"controller", "EVController"},
                                          {"regen_limit", "RegenLimit"}, {"aux_pump", "AuxPump"}})
    in.expect_type(instance, type);
  VoltParameters p;
  p.mass = in.number("body", "m");
  p.F0 = in.number("body", "F0");
  p.F1 = in.number("body", "F1");
  p.F2 = in.number("body", "F2");
  p.v_eps = in.number("body", "v_eps");
  p.g = in.number("body", "g");
  p.grade = in.number("flat", "k");
  p.wheel_radius = in.number("wheel", "radius");
  p.J_axle = in.number("axle", "J");
  p.final_drive = in.number("final_drive", "ratio");
  // Each sun drives its carrier at 1/(1 + ring/sun) with the ring held (both EV modes).
  p.ratio_A = p.final_drive * (1 + in.number("pg1", "ratio"));
  p.ratio_B = p.final_drive * (1 + in.number("pg2", "ratio"));
  p.spin_c0 = in.number("spin_loss", "c0");
  p.spin_c1 = in.number("spin_loss", "c1");
  p.spin_c2 = in.number("spin_loss", "c2");
  p.spin_w_eps = in.number("spin_loss", "w_eps");
  p.spin_factor = (1 + in.number("spin_loss", "k_p") * (in.number("spin_loss", "p_line") - in.number("spin_loss", "p_ref"))) *
                  std::exp(-in.number("spin_loss", "k_T") * (in.number("spin_loss", "T_oil") - in.number("spin_loss", "T_ref")));
  p.J_A = in.number("mga", "J");
  p.J_B = in.number("mgb", "J");
  p.tau_max_abs_A = in.number("mga", "tau_max_abs");
  p.tau_max_abs_B = in.number("mgb", "tau_max_abs");
  p.P_max_A = in.number("mga", "P_max");
  p.P_max_B = in.number("mgb", "P_max");
  p.loss_scale_A = in.number("mga", "loss_scale");
  p.loss_scale_B = in.number("mgb", "loss_scale");
  if (in.number("mga", "eta") > 0 || in.number("mgb", "eta") > 0)
    throw InputError("backward evaluation: a MotorGenerator with eta > 0 (no loss map) is not modelled");
  p.controller_ratio_A = in.number("controller", "ratio_A");
  p.controller_ratio_B = in.number("controller", "ratio_B");
  p.torque_ratio_AB = in.number("controller", "torque_ratio_AB");
  p.v_switch = in.number("controller", "v_switch");
  p.dv_hyst = in.number("controller", "dv_hyst");
  p.regen_tau_abs = in.number("regen_limit", "tau_abs");
  p.regen_P_max = in.number("regen_limit", "P_max");
  p.regen_v_fade = in.number("regen_limit", "v_fade");
  p.regen_r_wheel = in.number("regen_limit", "r_wheel");
  p.pump_P_base = in.number("aux_pump", "P_base");
  p.pump_k_mech = in.number("aux_pump", "k_mech");
  p.pump_r_wheel = in.number("aux_pump", "r_wheel");
  return p;
}

Interpolation interpolation_named(const std::string& name) {
  if (name == "smooth") return Interpolation::Smooth;
  if (name == "linear") return Interpolation::Linear;
  throw InputError("backward evaluation: unknown interpolation '" + name + "'");
}

// MotorGenerator's tau_max: the limit curve, the torque cap and the power limit.
double torque_limit(const Table1D& curve, double w, double tau_max_abs, double P_max) {
  return std::min(curve.value(std::abs(w)), P_max / std::max(std::abs(w), P_max / tau_max_abs));
}

// The delivered torque (the command clipped to +-limit) and its DC power from the loss map.
struct MotorPoint {
  double tau = 0, P_dc = 0;
  bool limited = false;
};

MotorPoint motor_point(const Table2D& loss, double loss_scale, double tau_cmd, double limit, double w) {
  MotorPoint m;
  m.tau = std::clamp(tau_cmd, -limit, limit);
  m.limited = m.tau != tau_cmd;
  const double tau_fwd = w < 0 ? -m.tau : m.tau;  // the maps cover w >= 0; backwards is the mirror image
  m.P_dc = m.tau * w + loss_scale * loss.value(std::abs(w), tau_fwd);
  return m;
}

}  // namespace

BackwardVolt BackwardVolt::load(const std::string& netlist_path, const std::string& cycle) {
  Netlist netlist = read_netlist(netlist_path);
  Library library = Library::standard();
  for (const std::string& file : netlist.library_files) library.load(file);
  use_drive_cycle(netlist, library, cycle);
  InstanceParameters in(netlist, library);
  const VoltParameters p = read_parameters(in);
  in.expect_type("cycle", "DriveCycle");
  Table1D speed = Table1D::from_csv(in.file("cycle", "file"), in.text("cycle", "time_column"),
                                    in.text("cycle", "speed_column"),
                                    interpolation_named(in.text("cycle", "interpolation")), Extrapolation::Hold);
  // MotorGenerator's tables: loss grid with held edges, limit curve linear and held.
  const auto limit = [&](const std::string& machine) {
    return Table1D::from_csv(in.file(machine, "limit_file"), "w", "tau_max", Interpolation::Linear, Extrapolation::Hold);
  };
  return BackwardVolt(p, std::move(speed), Table2D::from_grid_csv(in.file("mga", "loss_file"), Extrapolation::Hold),
                      Table2D::from_grid_csv(in.file("mgb", "loss_file"), Extrapolation::Hold), limit("mga"),
                      limit("mgb"));
}

BackwardVoltEnergies BackwardVolt::run(double step) const {
  const VoltParameters& p = p_;
  const double r = p.wheel_radius;
  const double J_rotating = p.J_axle + p.J_A * p.ratio_A * p.ratio_A + p.J_B * p.ratio_B * p.ratio_B;  // at the axle
  const double F_grade = p.mass * p.g * std::sin(std::atan(p.grade));
  const double t_start = speed_.xs().front(), t_end = speed_.xs().back();
  BackwardVoltEnergies e;
  bool low = true;  // EVController's `low` starts at 1 (the car starts at rest)
  double v1 = speed_.value(t_start);
  for (std::size_t k = 0;; ++k) {
    const double t = t_start + static_cast<double>(k) * step;
    if (t >= t_end - 1e-9 * step) break;
    const double dt = std::min(step, t_end - t);
    const double v0 = v1;  // the previous interval's end
    v1 = speed_.value(t + dt);
    // Mean speed and mean acceleration of the interval: m*a*v*dt sums to the change of kinetic
    // energy exactly, which is zero over a cycle from rest to rest.
    const double v = 0.5 * (v0 + v1), a = (v1 - v0) / dt;
    const double w_axle = v / r, alpha = a / r;

    const double F_road = p.F0 * std::tanh(v / p.v_eps) + p.F1 * v + p.F2 * v * std::abs(v);
    const double w_out = w_axle * p.final_drive;
    const double tau_spin =
        (p.spin_c0 * std::tanh(w_out / p.spin_w_eps) + p.spin_c1 * w_out + p.spin_c2 * w_out * std::abs(w_out)) *
        p.spin_factor;
    // The axle torque the motors must give (the driver's request once it tracks the trace).
    const double tau_req = r * (p.mass * a + F_road + F_grade) + J_rotating * alpha + p.final_drive * tau_spin;

    // RegenLimit, then EVController with its hysteresis around v_switch.
    const double regen_w = std::abs(v) / p.regen_r_wheel;
    const double regen_fade = p.regen_v_fade > 0 ? std::min(1.0, std::abs(v) / p.regen_v_fade) : 1.0;
    const double tau_regen_max =
        std::min(p.regen_tau_abs, p.regen_P_max / std::max(regen_w, p.regen_P_max / p.regen_tau_abs)) * regen_fade;
    const double tau_e = std::max(tau_req, -tau_regen_max);
    const double tau_brake = tau_e - tau_req;
    if (v < p.v_switch - p.dv_hyst) low = true;
    else if (v > p.v_switch + p.dv_hyst) low = false;

    const double w_A = p.ratio_A * w_axle, w_B = p.ratio_B * w_axle;
    const double limit_A = torque_limit(limit_A_, w_A, p.tau_max_abs_A, p.P_max_A);
    const double limit_B = torque_limit(limit_B_, w_B, p.tau_max_abs_B, p.P_max_B);
    const double cA = p.controller_ratio_A, cB = p.controller_ratio_B;
    const double tau_B_cmd = low ? tau_e / (cB + p.torque_ratio_AB * cA) : std::clamp(tau_e / cB, -limit_B, limit_B);
    const double tau_A_cmd = low ? p.torque_ratio_AB * tau_B_cmd : (tau_e - cB * tau_B_cmd) / cA;
    const bool ev2 = low || std::abs(tau_e) > cB * limit_B;

    const MotorPoint A = motor_point(loss_A_, p.loss_scale_A, tau_A_cmd, limit_A, w_A);
    const MotorPoint B = motor_point(loss_B_, p.loss_scale_B, tau_B_cmd, limit_B, w_B);
    // AuxPump sees the request; its bus-voltage guard (v^2/(v^2 + 1 V^2) at ~350 V) is 1 here.
    const double P_pump = p.pump_P_base + p.pump_k_mech * std::abs(tau_req * v / p.pump_r_wheel);

    e.mga += A.P_dc * dt;
    e.mgb += B.P_dc * dt;
    e.aux_pump += P_pump * dt;
    e.motor_mechanical += (A.tau * w_A + B.tau * w_B) * dt;
    e.spin_loss += tau_spin * w_out * dt;
    e.friction_brake += tau_brake * w_axle * dt;  // the trace is followed: the full blend, no tanh fade
    e.road_load += F_road * v * dt;
    if (ev2) e.ev2_time += dt;
    if (A.limited || B.limited) ++e.limited_steps;
    e.duration += dt;
    ++e.steps;
  }
  e.battery = e.mga + e.mgb + e.aux_pump;
  return e;
}

}  // namespace lever::bench
