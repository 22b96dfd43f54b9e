// The BMW i3 baseline (models/bmw_i3.toml) against Argonne's dynamometer measurements of a 2014
// i3, conservation of energy, the meaning of the variables a log map names, and its generated
// tables against their sources.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/support/run_lever.hpp"
#include "tests/support/signal_table.hpp"
#include "tests/support/summary_json.hpp"
#include "tools/motor_map/map_csv.hpp"

namespace {

using lever::test::json_number;
using lever::test::read_file;
using lever::test::run_lever;
using lever::test::ScratchDirectory;
using lever::test::source_path;

// The variables the log map of the real trips names (docs/bmw-i3.md).
const std::vector<std::string> log_map_signals = {"cycle.v_target", "body.v",      "battery.v", "battery.i",
                                                  "battery.SOC",    "battery.T",   "motor.tau", "motor.w",
                                                  "battery.P",      "motor.P_mech"};

struct CycleRun {
  std::string json;
  lever::test::SignalTable signals;
  double value(const std::string& key) const { return json_number(json, {key}); }
  double energy(const std::string& key) const { return json_number(json, {"energy_MJ", key}); }
};

const CycleRun& run_cycle(const std::string& cycle, const std::vector<std::string>& extra = {}) {
  static std::map<std::string, CycleRun> cache;
  std::string key = cycle;
  for (const std::string& e : extra) key += " " + e;
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const ScratchDirectory dir;
  std::vector<std::string> args = {"simulate", source_path("models/bmw_i3.toml"), "--cycle", cycle, "--signals",
                                   lever::test::signal_list(log_map_signals), "-o", dir.file("run.csv"),
                                   "--summary-json", dir.file("s.json")};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = run_lever(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return cache[key] = CycleRun{read_file(dir.file("s.json")), lever::test::read_signal_csv(dir.file("run.csv"))};
}

// Battery (DC) energy per km against Argonne's D3 chassis-dynamometer tests of a 2014 BMW i3 BEV
// (tests 61505019-21, May 2015, 25 C, hot start, HVAC off): UDDS 96.4, 96.6 and 96.7 Wh/km, HWFET
// 115.2 and 116.3, US06 154.0 and 152.4 (means 96.6, 115.7, 153.2), as tabulated from the D3 files
// by a public benchmark (docs/bmw-i3.md, "Validation"). Nothing in the model was fitted to them; 10 %
// is what an unfitted baseline can claim (the braking blend, the motor map and the cell data are
// estimates).
TEST(BmwI3, BatteryEnergyPerKmWithinTenPercentOfArgonne) {
  const std::map<std::string, double> measured_wh_per_km = {{"udds", 96.6}, {"hwfet", 115.7}, {"us06", 153.2}};
  for (const auto& [cycle, wh_per_km] : measured_wh_per_km) {
    const CycleRun& r = run_cycle(cycle);
    EXPECT_NEAR(r.value("battery_Wh_per_km"), wh_per_km, 0.10 * wh_per_km) << cycle;
    const double km = r.value("distance_km");
    EXPECT_NEAR(r.value("battery_energy_MJ") * 1e6 / 3600 / km, r.value("battery_Wh_per_km"), 1e-3) << cycle;
    EXPECT_EQ(r.value("soc_start"), 0.9) << cycle;
    EXPECT_LT(r.value("soc_end"), 0.9) << cycle;
  }
}

TEST(BmwI3, SpeedTrackingRmsUnderOneKilometrePerHour) {
  for (const char* cycle : {"udds", "hwfet", "us06"}) {
    const CycleRun& r = run_cycle(cycle);
    EXPECT_LT(r.value("speed_error_rms_kph"), 1.0) << cycle;
    EXPECT_LT(r.value("speed_error_max_kph"), 5.0) << cycle;
  }
}

// Energy bookkeeping closes to 1e-6 at a tight tolerance (the closure measures the model's
// conservation, not the tolerance); the cycle starts and ends at rest.
TEST(BmwI3, EnergyBookkeepingCloses) {
  const CycleRun& r = run_cycle("udds", {"--rtol", "1e-8"});
  const double battery = r.value("battery_energy_MJ");
  EXPECT_NEAR(battery, r.energy("motor") + r.energy("aux"), 1e-6 * battery);
  const double released = r.energy("battery_released");
  EXPECT_NEAR(released, battery + r.energy("hvac") + r.energy("battery_heat"), 1e-6 * released);
  const double motor = r.energy("motor");
  EXPECT_NEAR(motor, r.energy("motor_mechanical") + r.energy("motor_loss"), 1e-6 * motor);
  const double mechanical = r.energy("motor_mechanical");
  EXPECT_NEAR(mechanical, r.energy("road_load") + r.energy("friction_brake"), 1e-6 * mechanical);
  // The aux load is its constant power over the cycle.
  EXPECT_NEAR(r.energy("aux"), 186.0 * 1369.0 / 1e6, 1e-3 * r.energy("aux"));
}

// What the log map relies on: battery.i positive while discharging (P = v*i out of the pack),
// motor.tau the shaft torque (positive driving, negative regenerating), battery.T in kelvin, and
// body.v following cycle.v_target.
TEST(BmwI3, LogMapVariablesHaveTheirMeanings) {
  const lever::test::SignalTable& s = run_cycle("udds").signals;
  std::size_t driving = 0, regenerating = 0;
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double v = s.column("battery.v")[k], i = s.column("battery.i")[k];
    EXPECT_NEAR(v * i, s.column("battery.P")[k], 1e-6 * std::max(1.0, std::abs(v * i)));
    EXPECT_NEAR(s.column("motor.tau")[k] * s.column("motor.w")[k], s.column("motor.P_mech")[k],
                1e-6 * std::max(1.0, std::abs(s.column("motor.P_mech")[k])));
    EXPECT_GT(v, 96 * 3.0);
    EXPECT_LT(v, 96 * 4.2);
    EXPECT_NEAR(s.column("battery.T")[k], 298.15, 5.0);
    EXPECT_NEAR(s.column("body.v")[k], s.column("cycle.v_target")[k], 5 / 3.6);
    if (s.column("motor.P_mech")[k] > 10e3) {
      EXPECT_GT(s.column("motor.tau")[k], 0);
      EXPECT_GT(i, 0) << "driving discharges the pack at t = " << s.time()[k];
      ++driving;
    }
    if (s.column("motor.P_mech")[k] < -10e3) {
      EXPECT_LT(s.column("motor.tau")[k], 0);
      EXPECT_LT(i, 0) << "regeneration charges the pack at t = " << s.time()[k];
      ++regenerating;
    }
  }
  EXPECT_GT(driving, 50u);
  EXPECT_GT(regenerating, 20u);
  const auto& soc = s.column("battery.SOC");
  EXPECT_LT(soc.back(), soc.front());
}

TEST(BmwI3, MotorTablesAreWhatTheGeneratorMakesOfTheMachineFile) {
  using namespace lever::motor_map;
  const MachineSpec spec = read_machine_spec(source_path("models/bmw_i3/motor_machine.toml"));
  EXPECT_LE(largest_relative_difference(build_loss_grid(spec, design_machine(spec)),
                                        read_loss_table(source_path("models/bmw_i3/motor_loss.csv")), 1e-6),
            1e-9);
  EXPECT_LE(largest_relative_difference(build_limit_curve(spec),
                                        read_limit_curve(source_path("models/bmw_i3/motor_torque_limit.csv")), 1e-6),
            1e-9);
}

// A grid CSV (comment lines '#', a header of column breakpoints, rows of a breakpoint and values).
std::vector<std::vector<double>> read_grid(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::string cell;
    std::vector<double> row;
    bool corner = true;
    while (std::getline(cells, cell, ',')) {
      if (header && corner) {
        row.push_back(NAN);
      } else {
        row.push_back(std::stod(cell));
      }
      corner = false;
    }
    header = false;
    rows.push_back(row);
  }
  return rows;
}

// The i3 and Volt cell tables come from the same proxy cell scaled by capacity (30.51 Ah to 60 Ah
// and to 26 Ah): at 25 C the i3's resistances are the Volt's times 26/60, its capacitances times
// 60/26, and the OCV (capacity-free) is the same at every SOC and temperature. Away from 25 C the
// i3's three resistances follow one Arrhenius factor, 17.1 kJ/mol (models/bmw_i3/battery/README.md).
TEST(BmwI3, CellTablesAreTheProxyCellScaledToSixtyAmpHours) {
  const std::map<std::string, double> factor = {{"ocv", 1.0},         {"r0", 26.0 / 60}, {"r1", 26.0 / 60},
                                                {"r2", 26.0 / 60},    {"c1", 60 / 26.0}, {"c2", 60 / 26.0}};
  constexpr double kActivation = 17.1e3, kGas = 8.314462618, kReference = 298.15;
  for (const auto& [kind, k] : factor) {
    const auto i3 = read_grid(source_path("models/bmw_i3/battery/i3_cell_" + kind + ".csv"));
    const auto volt = read_grid(source_path("models/volt/battery/volt_cell_" + kind + ".csv"));
    ASSERT_EQ(i3.size(), volt.size()) << kind;
    ASSERT_GT(i3.size(), 5u) << kind;
    const bool resistance = kind[0] == 'r';
    std::size_t reference = 1;  // the 25 C column (the only one of the capacitances)
    while (reference + 1 < i3[0].size() && std::abs(i3[0][reference] - kReference) > 1e-6) ++reference;
    ASSERT_NEAR(i3[0][reference], kReference, 1e-6) << kind;
    for (std::size_t r = 0; r < i3.size(); ++r) {
      ASSERT_EQ(i3[r].size(), volt[r].size()) << kind;
      for (std::size_t c = 0; c < i3[r].size(); ++c) {
        if (r == 0 || c == 0) {
          if (!std::isnan(volt[r][c])) {
            EXPECT_EQ(i3[r][c], volt[r][c]) << kind << " breakpoints";
          }
        } else if (!resistance || c == reference) {
          EXPECT_NEAR(i3[r][c], k * volt[r][c], 1e-8 * std::abs(k * volt[r][c])) << kind << " row " << r;
        } else {
          const double arrhenius = std::exp(kActivation / kGas * (1.0 / i3[0][c] - 1.0 / kReference));
          const double expected = k * volt[r][reference] * arrhenius;
          EXPECT_NEAR(i3[r][c], expected, 1e-8 * expected) << kind << " row " << r << " column " << c;
        }
      }
    }
  }
}

}  // namespace
