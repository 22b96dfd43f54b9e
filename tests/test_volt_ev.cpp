// The Chevy Volt Gen II in EV mode (models/volt_ev.toml) against the measured energies of the
// reference study (Argonne dynamometer tests), conservation of energy, and the lever diagrams.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/summary_json.hpp"

namespace {

using lever::test::json_number;
using lever::test::read_file;
using lever::test::run_lever;
using lever::test::ScratchDirectory;
using lever::test::source_path;

struct CycleRun {
  std::string json;
  double value(const std::string& key) const { return json_number(json, {key}); }
  double energy(const std::string& key) const { return json_number(json, {"energy_MJ", key}); }
};

CycleRun run_cycle(const std::string& cycle, const std::vector<std::string>& extra = {}) {
  static std::map<std::string, CycleRun> cache;
  const std::string key = cycle + (extra.empty() ? "" : " " + extra.front() + extra.back());
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const ScratchDirectory dir;
  std::vector<std::string> args = {"simulate", source_path("models/volt_ev.toml"), "--cycle", cycle,
                                   "--signals", "body.v", "-o", dir.file("run.csv"), "--summary-json", dir.file("s.json")};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_lever(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return cache[key] = CycleRun{read_file(dir.file("s.json"))};
}

// Battery energy out of the pack, from SOC 0.9 and 25 C, within 5 % of the measured values
// (the study: UDDS 5.35, HWFET 7.85, US06 8.72 MJ). The regenerative-braking blend was fitted on
// UDDS alone; HWFET and US06 are predictions.
TEST(VoltEv, BatteryEnergyWithinFivePercentOfTheMeasuredValues) {
  const std::map<std::string, double> measured = {{"udds", 5.35}, {"hwfet", 7.85}, {"us06", 8.72}};
  for (const auto& [cycle, mj] : measured) {
    const CycleRun r = run_cycle(cycle);
    EXPECT_NEAR(r.value("battery_energy_MJ"), mj, 0.05 * mj) << cycle;
    EXPECT_EQ(r.value("soc_start"), 0.9) << cycle;
    EXPECT_LT(r.value("soc_end"), 0.9) << cycle;
  }
}

TEST(VoltEv, SpeedTrackingRmsUnderOneKilometrePerHour) {
  for (const char* cycle : {"udds", "hwfet", "us06"}) {
    const CycleRun r = run_cycle(cycle);
    EXPECT_LT(r.value("speed_error_rms_kph"), 1.0) << cycle;
    EXPECT_LT(r.value("speed_error_max_kph"), 5.0) << cycle;
  }
}

// Energy bookkeeping closes to 1e-6 (integrated tightly: the closure measures the model's
// conservation, not the tolerance). The cycle starts and ends at rest, so no kinetic energy is
// left over.
TEST(VoltEv, EnergyBookkeepingCloses) {
  const CycleRun r = run_cycle("udds", {"--rtol", "1e-8"});
  const double battery = r.value("battery_energy_MJ");
  EXPECT_NEAR(battery, r.energy("mga") + r.energy("mgb") + r.energy("aux_pump"), 1e-6 * battery);
  const double released = r.energy("battery_released");
  EXPECT_NEAR(released, battery + r.energy("hvac") + r.energy("battery_heat"), 1e-6 * released);
  const double motors_electrical = r.energy("mga") + r.energy("mgb");
  EXPECT_NEAR(motors_electrical, r.energy("motor_mechanical") + r.energy("motor_loss"), 1e-6 * motors_electrical);
  const double mechanical = r.energy("motor_mechanical");
  EXPECT_NEAR(mechanical,
              r.energy("road_load") + r.energy("spin_loss") + r.energy("clutch_slip") + r.energy("friction_brake"),
              1e-6 * mechanical);
}

// At a steady 60 km/h in one-motor EV mode the lever diagrams are static: PG2's tooth force (the
// sun torque) is MGB's torque, its ring carries ratio*F into clutch C2, PG1 carries nothing, and
// the carriers' (1 + ratio)*F drive the spin loss and, through the final drive, the road load.
TEST(VoltEv, ToothForcesEqualTheLeverValuesInSteadyState) {
  const ScratchDirectory dir;
  const auto run = run_lever({"simulate", source_path("models/volt_ev.toml"), "--cycle",
                              source_path("tests/models/volt_steady_cycle.csv"), "--rtol", "1e-8", "--interval", "0.1", "-o", dir.file("s.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const lever::test::SignalTable s = lever::test::read_signal_csv(dir.file("s.csv"));
  const double k = 1.8, final_drive = 2.64, r = 0.316;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    if (s.time()[i] < 70) continue;  // the driver's integrator has settled by then
    const double F2 = s.column("pg2.F")[i], F1 = s.column("pg1.F")[i];
    EXPECT_NEAR(s.column("controller.mode")[i], 1.0, 0) << "one-motor EV at " << s.time()[i];
    EXPECT_NEAR(F2, s.column("mgb.tau")[i], 1e-6 * std::abs(F2));
    EXPECT_NEAR(F1, 0.0, 1e-6 * std::abs(F2));
    EXPECT_NEAR(s.column("c2.tau")[i], -k * F2, 1e-6 * std::abs(F2)) << "C2 holds PG2's ring";
    const double output_torque = (1 + k) * (F1 + F2);
    const double road = s.column("body.F_road")[i] * r / final_drive;
    EXPECT_NEAR(output_torque - s.column("spin_loss.tau")[i], road, 1e-5 * road);
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

}  // namespace
