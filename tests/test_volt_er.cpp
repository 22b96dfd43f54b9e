// The Chevy Volt Gen II with its engine (models/volt_er.toml): each of the five modes in steady
// state against its lever diagram, conservation of energy, the mode changes of a US06 run from low
// SOC, and the charge-sustaining fuel economy against the EPA's dynamometer tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <tuple>
#include <toml++/toml.h>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/summary_json.hpp"

namespace {

using lever::test::json_number;
using lever::test::read_file;
using lever::test::run_lever;
using lever::test::ScratchDirectory;
using lever::test::SignalTable;
using lever::test::source_path;

constexpr double kRatio1 = 1.8, kRatio2 = 1.8, kFinalDrive = 2.64, kWheelRadius = 0.316;
// Inertias of the netlist (volt_ev.toml, engine.toml) and the EPA test weight, for kinetic energy.
constexpr double kJEngine = 0.15, kJMga = 0.03, kJMgb = 0.04, kJAxle = 3.26, kMass = 1757.7;

const std::string kSteadySignals =
    "controller.mode,body.v,body.F_road,body.P_loss,engine.w,engine.tau,engine.P_brake,mga.w,mga.tau,mga.P_mech,mga.P_dc,"
    "mgb.w,mgb.tau,mgb.P_mech,mgb.P_dc,pg1.F,pg2.F,c1.tau,c1.w_rel,c2.tau,c2.w_rel,owc.tau,owc.w_rel,spin_loss.tau,"
    "spin_loss.tau_in,spin_loss.P_loss,brakes.P_loss,battery.P,aux_pump.P_elec,axle.w";

// A cosine launch to `kph` over 30 s, then constant speed to `seconds`.
std::string write_steady_cycle(const ScratchDirectory& dir, double kph, int seconds) {
  const std::string path = dir.file("steady.csv");
  std::ofstream out(path);
  out << "cycSecs,cycMps\n";
  const double v = kph / 3.6;
  for (int t = 0; t <= seconds; ++t) out << t << "," << (t < 30 ? v * 0.5 * (1 - std::cos(M_PI * t / 30.0)) : v) << "\n";
  return path;
}

// The car held at `kph` from `soc`; the engine power follows the request alone (K_soc = 0), so
// that nothing drifts once the speed has settled. Rows of the last 20 s.
SignalTable steady_run(double kph, double soc, int seconds = 120) {
  const ScratchDirectory dir;
  const auto run = run_lever({"simulate", source_path("models/volt_er.toml"), "--cycle", write_steady_cycle(dir, kph, seconds),
                              "--set", "battery.SOC_start=" + std::to_string(soc), "--set", "controller.K_soc=0", "--rtol",
                              "1e-8", "--interval", "0.1", "--signals", kSteadySignals, "-o", dir.file("run.csv")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const SignalTable all = lever::test::read_signal_csv(dir.file("run.csv"));
  SignalTable last;
  last.names = all.names;
  last.columns.resize(all.names.size());
  for (std::size_t i = 0; i < all.rows(); ++i)
    if (all.time()[i] >= seconds - 20)
      for (std::size_t k = 0; k < all.names.size(); ++k) last.columns[k].push_back(all.columns[k][i]);
  return last;
}

// What every mode shares: the Willis equations of both sets with the carriers on the output, the
// output torque the road load's, and power balances (mechanical and electrical) closing.
void expect_common_steady_state(const SignalTable& s, double mode, const char* name) {
  ASSERT_GT(s.rows(), 100u) << name;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const auto at = [&](const char* k) { return s.column(k)[i]; };
    ASSERT_EQ(at("controller.mode"), mode) << name << " at " << s.time()[i];
    const double w_out = at("body.v") / kWheelRadius * kFinalDrive;
    const double w_ring2 = at("c2.w_rel");  // C2 is PG2's ring to the case
    EXPECT_NEAR(at("mga.w") + kRatio1 * at("engine.w"), (1 + kRatio1) * w_out, 1e-8 * w_out) << name;
    EXPECT_NEAR(at("mgb.w") + kRatio2 * w_ring2, (1 + kRatio2) * w_out, 1e-8 * w_out) << name;
    const double road = at("body.F_road") * kWheelRadius / kFinalDrive;
    const double output = (1 + kRatio1) * at("pg1.F") + (1 + kRatio2) * at("pg2.F") - at("spin_loss.tau");
    EXPECT_NEAR(output, road, 1e-5 * road) << name << ": the carriers drive the road load";
    const double delivered = at("mga.P_mech") + at("mgb.P_mech") + at("engine.P_brake");
    const double slip = at("c1.tau") * at("c1.w_rel") + at("c2.tau") * at("c2.w_rel") + at("owc.tau") * at("owc.w_rel");
    const double dissipated = at("body.P_loss") + at("spin_loss.P_loss") + at("brakes.P_loss") + slip;
    EXPECT_NEAR(delivered, dissipated, 1e-6 * dissipated) << name << ": mechanical power balance";
    const double battery = at("battery.P");
    EXPECT_NEAR(battery, at("mga.P_dc") + at("mgb.P_dc") + at("aux_pump.P_elec"), 1e-6 * std::abs(battery) + 1e-9)
        << name << ": the DC bus";
  }
}

// EV1 at 60 km/h, SOC 0.9 (charge depleting): MGB drives through PG2 with its ring on C2; PG1
// passes nothing and the engine stands.
TEST(VoltEr, EV1LeverDiagramInSteadyState) {
  const SignalTable s = steady_run(60, 0.9);
  expect_common_steady_state(s, 1, "EV1");
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const double F2 = s.column("pg2.F")[i];
    EXPECT_NEAR(s.column("engine.w")[i], 0.0, 1e-9);
    EXPECT_NEAR(s.column("pg1.F")[i], 0.0, 1e-8 * std::abs(F2));
    EXPECT_NEAR(F2, s.column("mgb.tau")[i], 1e-6 * std::abs(F2));
    EXPECT_NEAR(s.column("c2.tau")[i], -kRatio2 * F2, 1e-6 * std::abs(F2)) << "C2 holds PG2's ring";
  }
}

// EV2 at 10 km/h: MGA joins on PG1's sun; the one-way clutch holds PG1's ring with ratio*F.
TEST(VoltEr, EV2LeverDiagramInSteadyState) {
  const SignalTable s = steady_run(10, 0.9);
  expect_common_steady_state(s, 2, "EV2");
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const double F1 = s.column("pg1.F")[i], F2 = s.column("pg2.F")[i];
    EXPECT_NEAR(s.column("engine.w")[i], 0.0, 1e-9);
    EXPECT_NEAR(F1, s.column("mga.tau")[i], 1e-6 * std::abs(F1));
    EXPECT_NEAR(F2, s.column("mgb.tau")[i], 1e-6 * std::abs(F2));
    EXPECT_NEAR(F1, F2 / 9, 1e-6 * std::abs(F1)) << "the study's 1:9 launch split";
    EXPECT_NEAR(s.column("owc.tau")[i], -kRatio1 * F1, 1e-6 * std::abs(F1)) << "the one-way clutch holds PG1's ring";
    EXPECT_NEAR(s.column("c2.tau")[i], -kRatio2 * F2, 1e-6 * std::abs(F2));
  }
}

// LER at 30 km/h from SOC 0.2 (charge sustaining): the engine on PG1's ring, MGA on its sun
// reacting engine torque / ratio (the input split), PG2 as in EV with its ring on C2.
TEST(VoltEr, LERLeverDiagramInSteadyState) {
  const SignalTable s = steady_run(30, 0.2);
  expect_common_steady_state(s, 3, "LER");
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const double F1 = s.column("pg1.F")[i], F2 = s.column("pg2.F")[i];
    const double engine_on_ring = s.column("engine.tau")[i] - s.column("spin_loss.tau_in")[i];
    EXPECT_GT(s.column("engine.w")[i], 100.0) << "the engine runs";
    EXPECT_NEAR(s.column("c2.w_rel")[i], 0.0, 1e-9) << "PG2's ring held";
    EXPECT_NEAR(kRatio1 * F1, engine_on_ring, 1e-6 * std::abs(engine_on_ring)) << "PG1's ring carries ratio*F";
    EXPECT_NEAR(F1, s.column("mga.tau")[i], 1e-6 * std::abs(F1)) << "MGA reacts F";
    EXPECT_NEAR(F2, s.column("mgb.tau")[i], 1e-6 * std::abs(F2));
    EXPECT_NEAR(s.column("c2.tau")[i], -kRatio2 * F2, 1e-6 * std::abs(F2) + 1e-9);
    EXPECT_NEAR(s.column("c1.tau")[i], 0.0, 1e-9) << "C1 open";
  }
}

// FER at 57 km/h: C1 and C2 hold MGA and PG2's ring; the engine turns at the output speed times
// 1 + 1/ratio, which the EPA's test-car list gives as an N/V ratio of 55.2 rpm/mph. C1 carries
// MGA's torque less PG1's F, C2 that plus PG2's ring torque.
TEST(VoltEr, FERLeverDiagramAndTheEpaEngineSpeedRatio) {
  const SignalTable s = steady_run(57, 0.2);
  expect_common_steady_state(s, 4, "FER");
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const double F1 = s.column("pg1.F")[i], F2 = s.column("pg2.F")[i];
    const double engine_on_ring = s.column("engine.tau")[i] - s.column("spin_loss.tau_in")[i];
    const double v = s.column("body.v")[i];
    EXPECT_NEAR(s.column("mga.w")[i], 0.0, 1e-6) << "MGA held";
    const double rpm_per_mph = s.column("engine.w")[i] * 60 / (2 * M_PI) / (v / 0.44704);
    EXPECT_NEAR(rpm_per_mph, 55.2, 0.01 * 55.2) << "EPA N/V ratio in fixed-ratio mode";
    EXPECT_NEAR(kRatio1 * F1, engine_on_ring, 1e-6 * std::abs(engine_on_ring));
    EXPECT_NEAR(F2, s.column("mgb.tau")[i], 1e-6 * std::abs(F2) + 1e-9);
    const double c1 = s.column("mga.tau")[i] - F1;
    EXPECT_NEAR(s.column("c1.tau")[i], c1, 1e-6 * std::abs(F1));
    EXPECT_NEAR(s.column("c2.tau")[i], c1 - kRatio2 * F2, 1e-6 * std::abs(F1));
  }
}

// HER at 100 km/h: C1 ties MGA to PG2's ring, so MGA's torque is PG1's F plus PG2's ring torque
// (the compound split) and C1 carries the ring's ratio*F. The engine-speed loop interacts with
// the driver slowly here, so the run is longer before it is steady.
TEST(VoltEr, HERLeverDiagramInSteadyState) {
  const SignalTable s = steady_run(100, 0.2, 300);
  expect_common_steady_state(s, 5, "HER");
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const double F1 = s.column("pg1.F")[i], F2 = s.column("pg2.F")[i];
    const double engine_on_ring = s.column("engine.tau")[i] - s.column("spin_loss.tau_in")[i];
    EXPECT_NEAR(s.column("c2.w_rel")[i], s.column("mga.w")[i], 1e-8 * std::abs(s.column("mga.w")[i])) << "ring 2 on MGA";
    EXPECT_NEAR(kRatio1 * F1, engine_on_ring, 1e-5 * std::abs(engine_on_ring));
    EXPECT_NEAR(F2, s.column("mgb.tau")[i], 1e-5 * std::abs(F2));
    EXPECT_NEAR(s.column("mga.tau")[i], F1 + kRatio2 * F2, 1e-5 * std::abs(F1));
    EXPECT_NEAR(s.column("c1.tau")[i], kRatio2 * F2, 1e-5 * std::abs(F2));
    EXPECT_NEAR(s.column("c2.tau")[i], 0.0, 1e-9) << "C2 open";
  }
}

// ------------------------------------------------------------------ a US06 from low SOC

struct Us06Run {
  std::string json;
  SignalTable signals;
  double value(const std::vector<std::string>& path) const { return json_number(json, path); }
};

const Us06Run& us06_from_low_soc() {
  static const Us06Run run = [] {
    const ScratchDirectory dir;
    const auto r = run_lever({"simulate", source_path("models/volt_er.toml"), "--cycle", "us06", "--rtol", "1e-8", "--interval",
                              "0.1", "--signals", "controller.mode,body.v,engine.w,mga.w,mgb.w,axle.w", "-o", dir.file("run.csv"),
                              "--summary-json", dir.file("s.json")});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return Us06Run{read_file(dir.file("s.json")), lever::test::read_signal_csv(dir.file("run.csv"))};
  }();
  return run;
}

TEST(VoltEr, Us06FromLowSocVisitsEveryModeAndSustainsTheCharge) {
  const Us06Run& r = us06_from_low_soc();
  double total = 0;
  for (const char* mode : {"EV1", "EV2", "LER", "FER", "HER"}) {
    const double t = r.value({"time_s", mode});
    EXPECT_GT(t, 1.0) << mode;
    total += t;
  }
  EXPECT_NEAR(total, 600.0, 1e-6 * 600) << "the modes share the whole cycle";
  EXPECT_GT(r.value({"fuel_L"}), 0.5);
  EXPECT_GE(r.value({"engine_starts"}), 1.0);
  EXPECT_EQ(r.value({"soc_start"}), 0.2);
  EXPECT_NEAR(r.value({"soc_end"}), 0.22, 0.02) << "charge sustaining keeps the SOC about 0.22";
  EXPECT_LT(r.value({"speed_error_rms_kph"}), 1.0);
  EXPECT_LT(r.value({"speed_error_max_kph"}), 5.0);
}

// Mode changes go only the ways the clutches allow (an ER mode is left through LER, FER lies
// between LER and HER), and every clutch locks synchronized: a lock at a slip dw dissipates about
// J*dw^2/2, so 100 J over the whole cycle's dozens of locks means slips of a few rad/s at most.
TEST(VoltEr, ModeChangesFollowTheClutchSequenceAndLockSynchronized) {
  const Us06Run& r = us06_from_low_soc();
  const std::set<std::pair<int, int>> allowed = {{1, 2}, {2, 1}, {1, 3}, {2, 3}, {3, 1}, {3, 2}, {3, 4}, {4, 3}, {4, 5}, {5, 4}};
  const std::vector<double>& mode = r.signals.column("controller.mode");
  int changes = 0;
  for (std::size_t i = 1; i < mode.size(); ++i) {
    if (mode[i] == mode[i - 1]) continue;
    ++changes;
    EXPECT_TRUE(allowed.count({int(mode[i - 1]), int(mode[i])})) << mode[i - 1] << " -> " << mode[i] << " at "
                                                                 << r.signals.time()[i];
  }
  EXPECT_GT(changes, 10);
  EXPECT_LT(r.value({"energy_MJ", "clutch_slip"}) * 1e6, 100.0) << "J of slip heat";
}

// Energy bookkeeping over the cycle closes to 1e-6: the battery's energy is the machines' and the
// pump's; what the machines and the engine deliver at their shafts is what the road, the spin
// loss, slipping clutches and the friction brakes take, plus the kinetic energy left at the end.
TEST(VoltEr, EnergyBookkeepingCloses) {
  const Us06Run& r = us06_from_low_soc();
  const auto e = [&](const char* key) { return r.value({"energy_MJ", key}) * 1e6; };
  const double battery = r.value({"battery_energy_MJ"}) * 1e6;
  const double scale = std::abs(e("mga")) + std::abs(e("mgb")) + e("aux_pump");
  EXPECT_NEAR(battery, e("mga") + e("mgb") + e("aux_pump"), 1e-6 * scale);
  const SignalTable& s = r.signals;
  const std::size_t end = s.rows() - 1;
  const auto sq = [&](const char* k) { return s.column(k)[end] * s.column(k)[end]; };
  const double kinetic = 0.5 * (kMass * sq("body.v") + kJAxle * sq("axle.w") + kJEngine * sq("engine.w") +
                                kJMga * sq("mga.w") + kJMgb * sq("mgb.w"));
  const double delivered = e("motor_mechanical") + e("engine_brake");
  const double taken = e("road_load") + e("spin_loss") + e("clutch_slip") + e("friction_brake") + kinetic;
  EXPECT_NEAR(delivered, taken, 1e-6 * e("engine_brake"));
}

// Charge-sustaining fuel economy against the EPA's dynamometer tests of the 2016 Volt (test-car
// list 16tstcar.csv, charge-sustaining gasoline rows: FTP 58.5, HWFE 61.2, US06 41.7 mpg,
// unadjusted). Started at the controller's SOC 0.22; the little energy the pack gains or gives is
// converted to fuel at the run's own engine efficiency times 0.85 for the generator path. The
// model's engine and transmission are built from public figures and correlations, not fitted to
// these tests, hence 20 %; it comes out 12-13 % thirsty (docs/volt-er.md).
TEST(VoltEr, ChargeSustainingFuelEconomyWithinTwentyPercentOfTheEpaTests) {
  const std::vector<std::tuple<const char*, double, double>> cycles = {
      {"udds", 11.99, 58.5}, {"hwfet", 16.51, 61.2}, {"us06", 12.89, 41.7}};
  for (const auto& [cycle, km, epa_mpg] : cycles) {
    const ScratchDirectory dir;
    const auto run = run_lever({"simulate", source_path("models/volt_er.toml"), "--cycle", cycle, "--set",
                                "battery.SOC_start=0.22", "--signals", "body.v", "-o", dir.file("run.csv"), "--summary-json",
                                dir.file("s.json")});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string json = read_file(dir.file("s.json"));
    const double fuel_J = json_number(json, {"energy_MJ", "fuel"}) * 1e6;
    const double efficiency = json_number(json, {"energy_MJ", "engine_brake"}) * 1e6 / fuel_J;
    const double battery_J = json_number(json, {"battery_energy_MJ"}) * 1e6;
    const double litres = (fuel_J + battery_J / (0.85 * efficiency)) / 43e6 / 0.745;
    const double mpg = km / litres * 2.35215;
    EXPECT_NEAR(mpg, epa_mpg, 0.2 * epa_mpg) << cycle;
  }
}

// The split modes' operating line is 90 % of the engine's full-load power, recomputed here from
// the two public points (140 N*m at 4300 rpm, 75 kW at 5600 rpm) rather than read from Engine.
TEST(VoltEr, OperatingLineIsNinetyPercentOfTheFullLoadCurve) {
  const auto file = toml::parse_file(source_path("libraries/vehicles/volt_er.toml"));
  const toml::table& line = *file["ERController"]["tables"]["w_line"].as_table();
  const double rpm = 2 * M_PI / 60, w_peak = 4300 * rpm, w_max = 5600 * rpm;
  const double k = (1 - 75e3 / w_max / 140) / std::pow(w_max / w_peak - 1, 2);
  const toml::array& x = *line["x"].as_array();
  const toml::array& y = *line["y"].as_array();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double w = y[i].value<double>().value(), power = x[i].value<double>().value();
    // within 0.2 %: Engine's k_full is the curvature rounded to four digits
    EXPECT_NEAR(power, 0.9 * 140 * (1 - k * std::pow(w / w_peak - 1, 2)) * w, 2e-3 * power) << "at " << w / rpm << " rpm";
  }
}

// `lever inspect --constraints --mode NAME`: the planetary forces always, a clutch's torque only in
// the modes that lock it.
TEST(VoltEr, InspectListsTheConstraintForcesActingInEachMode) {
  const std::map<std::string, std::vector<std::string>> locked = {
      {"EV1", {"c2.friction.tau", "owc.tau"}}, {"EV2", {"c2.friction.tau", "owc.tau"}}, {"LER", {"c2.friction.tau"}},
      {"FER", {"c1.tau", "c2.friction.tau"}}, {"HER", {"c1.tau"}}};
  for (const auto& [mode, forces] : locked) {
    const auto run = run_lever({"inspect", source_path("models/volt_er.toml"), "--constraints", "--mode", mode});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string active = run.out.substr(0, run.out.find("not acting"));
    const std::string idle = run.out.substr(run.out.find("not acting"));
    EXPECT_NE(active.find("active constraint forces (" + std::to_string(2 + forces.size()) + ")"), std::string::npos) << run.out;
    for (const char* gear : {"pg1.F [", "pg2.F ["}) EXPECT_NE(active.find(gear), std::string::npos) << mode;
    for (const char* clutch : {"c1.tau", "c2.friction.tau", "owc.tau"}) {
      const bool is_locked = std::find(forces.begin(), forces.end(), clutch) != forces.end();
      EXPECT_EQ(active.find(std::string(clutch) + " [") != std::string::npos, is_locked) << mode << " " << clutch;
      EXPECT_EQ(idle.find(clutch) != std::string::npos, !is_locked) << mode << " " << clutch;
    }
  }
  const auto bad = run_lever({"inspect", source_path("models/volt_er.toml"), "--constraints", "--mode", "EV3"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("EV1, EV2, LER, FER, HER"), std::string::npos) << bad.err;
}

}  // namespace
