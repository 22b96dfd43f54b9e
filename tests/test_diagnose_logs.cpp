// lever diagnose on foreign logs (issue 7): logs the project makes itself in the TU Munich i3
// dataset's format (';', units in brackets, a Latin-1 degree sign, the current negative while
// discharging, SOC in %), read through the shipped map models/maps/bmw_i3_log.toml, with a cabin
// heater concealed in the truth: a load set by the ambient temperature, which only the log's
// context channel carries. The heater's energy is the truth's own, never lever's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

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

constexpr double kGHeat = 150.0;   // [W/K] the concealed heater
constexpr double kHeatsBelow = 291.15;  // [K] AmbientLoad's default T_heat, 18 C

// Hills: the road climbs 30 m and comes back down every kilometre (of distance, as a real road's
// elevation is: a car at rest stays where it is).
double hill_elevation(double distance) { return 500.0 + 15.0 * (1.0 - std::cos(2.0 * M_PI * distance / 1000.0)); }

// What the truth carries beyond the model as written.
struct Truth {
  double ambient_c = 22.0;     // constant ambient; the heater draws kGHeat*(18 C - it)
  bool hill = false;           // on the road of hill_elevation (ElevationGrade reading it as a table)
  double payload_kg = 0.0;     // on top of the EPA test weight
  double regen_cap = 0.0;      // [N*m] RegenLimit's tau_abs at the axle (0: the model's own)
  double regen_power = 0.0;    // [W] RegenLimit's P_max at the wheels (0: the model's own)
  double map_fix_s = 0.0;      // > 0: the log's elevation is a map's, the road's at a fix every so many
                               // seconds and linear in time between (it moves while the car stands)
  double wander_m = 0.0;       // > 0 on a flat road: the log's elevation wanders by so many metres
                               // either side over the distance driven, as a map's does on a flat trip
  double ac_W = 0.0;           // an air conditioning's compressor: a constant load on the pack
  double r_scale = 1.0;        // the real pack's resistance level against the model's tables
  double level_V = 0.0;        // the real pack's voltage level above the model's (its own OCV curve)
  double soc_capacity_Ah = 60.0;  // the capacity the logged SoC counts against (the battery management's own)
};

// The i3 with the truth's heater, hills, payload and regeneration cap. `distance`: the car's
// distance over time (a flat run of the same cycle), for the hills' table.
std::string write_truth(const ScratchDirectory& dir, const Truth& truth, const SignalTable* distance = nullptr) {
  const std::string path = dir.file("truth.toml");
  std::ofstream out(path);
  const bool hill = truth.hill && distance;
  const double ambient_c = truth.ambient_c;
  if (hill) {
    std::ofstream table(dir.file("hill.csv"));
    table << "time,value\n";
    for (std::size_t k = 0; k < distance->rows(); ++k)
      if (k == 0 || distance->time()[k] > distance->time()[k - 1])
        table << distance->time()[k] << "," << hill_elevation(distance->column("body.s")[k]) << "\n";
  }
  out << "[model]\nbase = \"" << source_path("models/bmw_i3.toml") << "\"\n"
      << (hill ? "remove = [\"flat\"]\n\n[components.road]\ntype = \"ElevationGrade\"\nscale = 1.0\nfile = \"" +
                     dir.file("hill.csv") + "\"\n\n"
               : "\n")
      << "[components.ambient]\ntype = \"Constant\"\nk = " << ambient_c + 273.15 << "\n\n"
      << "[components.heater]\ntype = \"AmbientLoad\"\nG_heat = " << kGHeat << "\n\n"
      << "[components.battery]\nT_start = \"" << ambient_c << " C\"\nT_amb = \"" << ambient_c << " C\"\n"
      << "SOC_start = 0.8\nr_scale = " << truth.r_scale << "\n\n"
      << (truth.ac_W > 0 ? "[components.ac]\ntype = \"ConstantLoad\"\nP = " + std::to_string(truth.ac_W) + "\n\n" : "")
      << "[components.body]\nm = \"" << 1417.5 + truth.payload_kg << " kg\"\n\n"
      << (truth.regen_cap > 0 || truth.regen_power > 0 ? "[components.regen_limit]\n" : "")
      << (truth.regen_cap > 0 ? "tau_abs = \"" + std::to_string(truth.regen_cap) + " N*m\"\n" : "")
      << (truth.regen_power > 0 ? "P_max = \"" + std::to_string(truth.regen_power) + " W\"\n" : "") << "\n"
      << "[connections]\nheater_T = [\"ambient.y\", \"heater.T\"]\n"
      << "heater_p = [\"battery.p\", \"heater.p\"]\nheater_n = [\"battery.n\", \"heater.n\"]\n"
      << (truth.ac_W > 0 ? "ac_p = [\"battery.p\", \"ac.p\"]\nac_n = [\"battery.n\", \"ac.n\"]\n" : "")
      << (hill ? "road_grade = [\"road.y\", \"body.grade\"]\nroad_v = [\"body.speed\", \"road.v\"]\n" : "");
  return path;
}

struct TruthLog {
  std::string log;
  double heater_J = 0.0;  // the truth's heater energy over the log
};

// Simulates the truth on `cycle` and writes what the car's logger would: the dataset's columns
// and units, a Latin-1 header, the current's sign flipped, the elevation (500 m when flat), the
// accelerometer (the body's specific force: its acceleration plus g times the grade, with the
// car's vibration on it).
TruthLog make_log(const ScratchDirectory& dir, const std::string& name, const std::string& cycle, double seconds,
                  const Truth& truth) {
  const double ambient_c = truth.ambient_c;
  const bool hill = truth.hill;
  const std::string out = dir.file(name + "_truth.csv");
  const auto simulate = [&](const std::string& truth) {
    const auto run = run_lever({"simulate", truth, "--cycle", cycle, "--stop-time", std::to_string(seconds), "--interval", "0.1",
                                "--signals", "body.v,body.s,battery.v,battery.i,battery.SOC,battery.T,motor.tau,heater.E_elec,body.a_long",
                                "-o", out});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return lever::test::read_signal_csv(out);
  };
  SignalTable s = simulate(write_truth(dir, truth));
  if (hill) s = simulate(write_truth(dir, truth, &s));
  TruthLog t;
  t.log = dir.file(name + ".csv");
  std::ofstream log(t.log, std::ios::binary);
  const std::string deg = "\xb0";  // Latin-1, as the dataset writes it
  log << "Time [s];Velocity [km/h];Elevation [m];Motor Torque [Nm];Battery Voltage [V];Battery Current [A];"
      << "Battery Temperature [" << deg << "C];SoC [%];Heating Power CAN [kW];Ambient Temperature [" << deg << "C];"
      << "Longitudinal Acceleration [m/s^2]\n";
  // the logged elevation: the road's where the car is, or a map's between fixes in time
  std::vector<double> fix_time, fix_z;
  for (std::size_t k = 0; k < s.rows(); ++k)
    if (truth.map_fix_s > 0 && (fix_time.empty() || s.time()[k] >= fix_time.back() + truth.map_fix_s - 1e-6)) {
      fix_time.push_back(s.time()[k]);
      fix_z.push_back(hill_elevation(s.column("body.s")[k]));
    }
  const auto logged_elevation = [&](std::size_t k) {
    if (!hill) return 500.0 + truth.wander_m * std::sin(2.0 * M_PI * s.column("body.s")[k] / 800.0);
    if (fix_time.empty()) return hill_elevation(s.column("body.s")[k]);
    const std::size_t j = std::upper_bound(fix_time.begin(), fix_time.end(), s.time()[k]) - fix_time.begin();
    if (j >= fix_time.size()) return fix_z.back();
    const double w = (s.time()[k] - fix_time[j - 1]) / (fix_time[j] - fix_time[j - 1]);
    return fix_z[j - 1] + w * (fix_z[j] - fix_z[j - 1]);
  };
  // the accelerometer's scatter: the real logs' reading less the derivative of their speed has a
  // standard deviation of 0.2 m/s^2 at 10 Hz (the car's vibration); the same seed for every log
  std::mt19937 generator(7);
  std::normal_distribution<double> vibration(0.0, 0.2);
  double previous = -1;
  for (std::size_t k = 0; k < s.rows(); ++k) {
    const double time = s.time()[k];
    if (time <= previous) continue;  // an event's repeated row
    previous = time;
    const double heater_W = kGHeat * std::max(0.0, kHeatsBelow - (ambient_c + 273.15));
    const double soc_start = s.column("battery.SOC")[0];
    const double logged_soc = soc_start - (soc_start - s.column("battery.SOC")[k]) * 60.0 / truth.soc_capacity_Ah;
    char row[400];
    std::snprintf(row, sizeof row, "%.1f;%.3f;%.2f;%.2f;%.3f;%.3f;%.2f;%.3f;%.3f;%.1f;%.2f\n", time, s.column("body.v")[k] * 3.6,
                  logged_elevation(k),
                  s.column("motor.tau")[k], s.column("battery.v")[k] + truth.level_V, -s.column("battery.i")[k],
                  s.column("battery.T")[k] - 273.15, 100 * logged_soc, heater_W / 1e3, ambient_c, s.column("body.a_long")[k] + vibration(generator));
    log << row;
  }
  t.heater_J = s.column("heater.E_elec").back();
  return t;
}

// Rewrites the cells of column `column` (0-based) in the rows whose time lies in [from, to].
void rewrite_column(const std::string& log, std::size_t column, double from, double to,
                    const std::function<std::string(const std::string&)>& change) {
  std::ifstream in(log, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::string line, out;
  bool header = true;
  while (std::getline(text, line)) {
    const double time = std::atof(line.c_str());
    if (!header && time >= from - 1e-6 && time <= to + 1e-6) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ';');) cells.push_back(cell);
      cells[column] = change(cells[column]);
      line.clear();
      for (std::size_t k = 0; k < cells.size(); ++k) line += (k ? ";" : "") + cells[k];
    }
    header = false;
    out += line + "\n";
  }
  std::ofstream(log, std::ios::binary) << out;
}

// The logger's own fault: one sample of the voltage column (Battery Voltage [V]) 15 V off, at `time`.
void add_voltage_spike(const std::string& log, double time) {
  rewrite_column(log, 4, time, time, [](const std::string& v) { return std::to_string(std::atof(v.c_str()) + 15.0); });
}

// lever diagnose on the i3 through the shipped map: `logs` are the --recording and --holdout
// arguments; the report goes to dir/out.
lever::test::CliRun diagnose_i3(const ScratchDirectory& dir, const std::vector<std::string>& logs) {
  std::vector<std::string> arguments = {"diagnose", source_path("models/bmw_i3.toml"), "--map",
                                        source_path("models/maps/bmw_i3_log.toml")};
  arguments.insert(arguments.end(), logs.begin(), logs.end());
  arguments.insert(arguments.end(), {"--report", dir.file("out")});
  return run_lever(arguments);
}

// diagnosis.json from the entry of `effect` in its verdicts on, "" when it was not found there
// (the candidates of the last round, listed after the verdicts, do not count).
std::string found_effect(const std::string& json, const std::string& effect) {
  const std::size_t verdicts = json.find("\"verdicts\": [");
  if (verdicts == std::string::npos) return "";
  const std::size_t at = json.find("{\"effect\": \"" + effect + "\"", verdicts);
  return at == std::string::npos || at > json.find("\"remaining\": ", verdicts) ? "" : json.substr(at);
}

// Fitted on a winter log (2 C) and held out on a summer one (22 C, inside the ambient load's
// dead band: the heater is off). The heater's power follows the ambient temperature, which only the log's
// context channel carries: diagnose must name ambient_load, not a constant load (which the summer
// log refutes), with G_heat and the energy it draws near the truth's. A spike the logger put in
// the voltage is reported as a defect and excluded, not explained.
TEST(DiagnoseLogs, AConcealedCabinHeaterIsFoundThroughTheLogsAmbientTemperature) {
  const ScratchDirectory dir;
  const TruthLog winter = make_log(dir, "winter", "udds", 300, {.ambient_c = 2.0});
  add_voltage_spike(winter.log, 123.4);
  const TruthLog summer = make_log(dir, "summer", "hwfet", 300, {});
  ASSERT_GT(winter.heater_J, 0.5e6);
  const auto run = diagnose_i3(dir, {"--recording", winter.log, "--holdout", summer.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  EXPECT_NE(json.find("\"verdict\": {\"effect\": \"ambient_load\""), std::string::npos) << run.out;
  EXPECT_NEAR(json_number(json, {"verdict", "parameters", "G_heat"}), kGHeat, 0.15 * kGHeat) << run.out;
  EXPECT_NEAR(json_number(json, {"energy_J", winter.log}), winter.heater_J, 0.2 * winter.heater_J) << run.out;
  EXPECT_NEAR(json_number(json, {"energy_J", summer.log}), 0.0, 0.01 * winter.heater_J) << "off in the dead band";
  EXPECT_NE(json.find("\"verdicts\": [{\"effect\": \"ambient_load\""), std::string::npos);
  const std::size_t defects = json.find("\"defects\": {\"" + winter.log + "\": [{\"channel\": \"battery.v\", \"kind\": \"spike\"");
  EXPECT_NE(defects, std::string::npos) << json.substr(json.find("\"defects\""), 300);
  EXPECT_NEAR(json_number(json.substr(defects), {"t_start"}), 123.4, 0.05);
  EXPECT_NE(run.out.find("spike"), std::string::npos) << "standard output says so";
  // Replayed through the map, the revised model gets each log's ambient temperature, start and
  // drive as diagnose did: the after figure to 0.1 %, and on the winter log the truth's energy
  // (the log's own v*i, the truth's simulation), which the model as written misses by the heater.
  for (const TruthLog* log : {&winter, &summer}) {
    const auto replay = run_lever({"simulate", dir.file("out/model_revised.toml"), "--replay", log->log, "--map",
                                   source_path("models/maps/bmw_i3_log.toml")});
    ASSERT_EQ(replay.exit_code, 0) << replay.err;
    const std::string context = replay.out.substr(replay.out.find("context: "), 60);
    EXPECT_NE(context.find("T_ambient"), std::string::npos) << replay.out;
    const std::size_t entry = json.find("\"" + log->log + "\": {\"full_path\": ");
    ASSERT_NE(entry, std::string::npos) << log->log;
    const double after = json_number(json.substr(entry), {"after", "energy_error_pct"});
    const std::size_t at = replay.out.find("error ");
    ASSERT_NE(at, std::string::npos) << replay.out;
    EXPECT_NEAR(std::strtod(replay.out.c_str() + at + 6, nullptr), after, 0.1) << replay.out;
  }
  {
    const std::size_t entry = json.find("\"" + winter.log + "\": {\"full_path\": ");
    const double before = json_number(json.substr(entry), {"before", "energy_error_pct"});
    const double after = json_number(json.substr(entry), {"after", "energy_error_pct"});
    EXPECT_GT(before, 10.0) << "the heater the model as written lacks";
    EXPECT_LT(std::abs(after), 2.0);
  }
  // the revised model runs on its own, heater unbound (20 C, inside the dead band)
  const auto revised = run_lever({"simulate", dir.file("out/model_revised.toml"), "--cycle", "udds", "--stop-time", "60",
                                  "--signals", "body.v", "-o", dir.file("revised.csv")});
  EXPECT_EQ(revised.exit_code, 0) << revised.err;
}

// A summer trip with the air conditioning on (800 W), in a car whose pack is not the model's: its
// resistance 30 % below the proxy cell's tables, its voltage 0.8 V above them and its SoC counted
// against 61.7 Ah, as the real trips' are (models/bmw_i3.toml). The netlist declares those
// unknown ([diagnose]): the load is fitted with them free, so the voltage does not size it by
// where the proxy's level sits, and it is not taken for an offset of the current sensor, which
// would leave the SOC it took unexplained. (Here the current, fitted to its noise, outweighs the
// SoC's slope; on the real summer trip, whose current the model misses by 1.8 A RMS, that slope
// took 19 % of a concealed load until the capacity was declared: bench/README.md.)
TEST(DiagnoseLogs, AnAirConditioningIsSizedWithThePacksVoltageLevelFree) {
  const ScratchDirectory dir;
  constexpr double kAc = 800.0, kSeconds = 600.0;
  const Truth summer{.ac_W = kAc, .r_scale = 0.7, .level_V = 0.8, .soc_capacity_Ah = 61.7};
  const TruthLog fitted = make_log(dir, "fitted", "udds", kSeconds, summer);
  const TruthLog held = make_log(dir, "held", "hwfet", 300, summer);
  const auto run = diagnose_i3(dir, {"--recording", fitted.log, "--holdout", held.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  std::string load = found_effect(json, "constant_load");
  if (load.empty()) load = found_effect(json, "ambient_load");  // at a constant ambient, the same load
  ASSERT_FALSE(load.empty()) << run.out;
  EXPECT_EQ(json.find("\"verdict\": {\"effect\": \"sensor_offset\""), std::string::npos) << run.out;
  EXPECT_NEAR(json_number(load, {"energy_J", fitted.log}), kAc * kSeconds, 0.15 * kAc * kSeconds) << run.out;
}

// Winter and summer fitted together, none held out: the heater is inactive on the summer log
// (22 C, inside the dead band), which leaves it as it was. That is no reason to reject the heater;
// a constant load, which the summer log refutes, is not named.
TEST(DiagnoseLogs, AHeaterIsFoundWhenASummerLogIsFittedBesideTheWinterOne) {
  const ScratchDirectory dir;
  const TruthLog winter = make_log(dir, "winter", "udds", 300, {.ambient_c = 2.0});
  const TruthLog summer = make_log(dir, "summer", "hwfet", 300, {});
  const auto run = diagnose_i3(dir, {"--recording", winter.log, "--recording", summer.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  EXPECT_NE(json.find("\"verdict\": {\"effect\": \"ambient_load\""), std::string::npos) << run.out;
  EXPECT_NEAR(json_number(json, {"verdict", "parameters", "G_heat"}), kGHeat, 0.15 * kGHeat) << run.out;
  EXPECT_NEAR(json_number(json, {"energy_J", winter.log}), winter.heater_J, 0.2 * winter.heater_J) << run.out;
  const std::size_t verdicts = json.find("\"verdicts\": [");
  ASSERT_NE(verdicts, std::string::npos);
  const std::string found = json.substr(verdicts, json.find("\"energy_J\"", verdicts) - verdicts);
  // no constant load among the effects found (the verdict's "why" may name it as a runner-up)
  EXPECT_EQ(found.find("{\"effect\": \"constant_load\""), std::string::npos) << found;
  EXPECT_NE(run.out.find("No held-out recording confirms it."), std::string::npos) << run.out;
}

// Two effects at once: the winter log also climbs and descends hills of 30 m. Both are found, one
// after the other, the first refitted together with the second. (Before the shaft as recorded,
// a heater inserted alone absorbed part of the hills: 230 W/K took their climb. Now the heater is
// fitted from the electrical channels and the hills from the torque.)
TEST(DiagnoseLogs, AHeaterAndAHillAreFoundOneAfterTheOther) {
  const ScratchDirectory dir;
  const TruthLog winter = make_log(dir, "winter", "udds", 600, {.ambient_c = 2.0, .hill = true});
  const TruthLog summer = make_log(dir, "summer", "hwfet", 300, {});
  const auto run = diagnose_i3(dir, {"--recording", winter.log, "--holdout", summer.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  const std::string heater = found_effect(json, "ambient_load"), grade = found_effect(json, "grade_profile");
  ASSERT_FALSE(heater.empty()) << run.out;
  ASSERT_FALSE(grade.empty()) << run.out;
  // whichever came first, each as refitted together with the other
  EXPECT_NEAR(json_number(grade, {"parameters", "scale[winter.csv]"}), 1.0, 0.15) << run.out;
  EXPECT_NEAR(json_number(heater, {"parameters", "G_heat"}), kGHeat, 0.15 * kGHeat) << run.out;
  EXPECT_NEAR(json_number(heater, {"energy_J", winter.log}), winter.heater_J, 0.2 * winter.heater_J);
  // in whichever round, the heater is a load the model left out, not a parameter it has wrong
  // (a later round's edit carries the earlier effects' changes too)
  EXPECT_NE(heater.find("The model left out ambient_load"), std::string::npos) << heater;
  const std::string revised = read_file(dir.file("out/model_revised.toml"));
  EXPECT_NE(revised.find("AmbientLoad"), std::string::npos);
  EXPECT_NE(revised.find("ElevationGrade"), std::string::npos);
}

// A payload in one of two fitting logs (summer: the heater is off): 200 kg, two passengers and
// their luggage, on top of the EPA test weight the model carries. One mass for both logs would
// be wrong for each; diagnose fits the payload per recording and says so, and the held-out log
// keeps the model as written.
TEST(DiagnoseLogs, APayloadCarriedOnOneTripIsFittedPerRecording) {
  const ScratchDirectory dir;
  constexpr double kPayload = 200.0;
  const TruthLog loaded = make_log(dir, "loaded", "udds", 500, {.payload_kg = kPayload});
  const TruthLog empty = make_log(dir, "empty", "us06", 300, {});
  const TruthLog held = make_log(dir, "held", "hwfet", 300, {});
  const auto run = diagnose_i3(dir, {"--recording", loaded.log, "--recording", empty.log, "--holdout", held.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  ASSERT_NE(json.find("\"verdict\": {\"effect\": \"payload\""), std::string::npos) << run.out;
  EXPECT_NEAR(json_number(json, {"verdict", "parameters", "m_extra[loaded.csv]"}), kPayload, 0.2 * kPayload) << run.out;
  EXPECT_NEAR(json_number(json, {"verdict", "parameters", "m_extra[empty.csv]"}), 0.0, 0.2 * kPayload) << run.out;
  EXPECT_NE(run.out.find("fitted per recording"), std::string::npos) << run.out;
  // the revised model is the model as written for any other recording: the payloads are comments
  const std::string revised = read_file(dir.file("out/model_revised.toml"));
  EXPECT_NE(revised.find("while simulating"), std::string::npos) << revised;
  EXPECT_EQ(revised.find("\nm = "), std::string::npos) << revised;
}

// The shaft as recorded: the log measures the motor torque, so the pack is driven by it. A hill
// the model lacks then moves no battery energy (energy is conserved across the split: the pack
// draws what the truth's did for the truth's torque and speed), and shows in the torque the
// model asked for instead, against the recorded torque.
TEST(DiagnoseLogs, AHillTheModelLacksShowsInTheTorqueAndNotInThePack) {
  const ScratchDirectory dir;
  const TruthLog hilly = make_log(dir, "hilly", "udds", 400, {.hill = true});
  const TruthLog flat = make_log(dir, "flat", "udds", 400, {});
  const auto run = diagnose_i3(dir, {"--recording", hilly.log, "--holdout", flat.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  const double hill_torque = json_number(json, {"baseline", hilly.log, "signals", "motor.tau", "rmse"});
  const double flat_torque = json_number(json, {"holdout", "before", "nrmse", "motor.tau"});
  EXPECT_LT(std::abs(json_number(json, {"baseline", hilly.log, "battery_energy_error_pct"})), 0.2) << run.out;
  EXPECT_GT(hill_torque, 5.0) << run.out;  // 30 m over 500 m of road: about 4 % grade, 20 N*m at the motor
  EXPECT_LT(flat_torque, 0.01) << run.out;
  EXPECT_NE(run.out.find("grade_profile"), std::string::npos) << run.out;
}

// The hills again, logged the way the i3's logger does: its elevation is a map's, the road's at a
// fix every 10 s and a straight line in time between, so it climbs and descends while the car
// stands at a light. Read over the distance driven, the grade is the road's mean slope between
// nodes 100 m apart, and the hills are found at their own scale. (Read over time they are found
// too, at 0.93 against 1.08 over distance: on these hills the crawls are short.)
TEST(DiagnoseLogs, AHillLoggedFromAMapIsFoundOverTheDistanceDriven) {
  const ScratchDirectory dir;
  const TruthLog hilly = make_log(dir, "hilly", "udds", 500, {.hill = true, .map_fix_s = 10.0});
  const TruthLog flat = make_log(dir, "flat", "hwfet", 300, {});
  const auto run = diagnose_i3(dir, {"--recording", hilly.log, "--holdout", flat.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  const std::string grade = found_effect(json, "grade_profile");
  ASSERT_FALSE(grade.empty()) << run.out;
  EXPECT_NEAR(json_number(grade, {"parameters", "scale[hilly.csv]"}), 1.0, 0.15) << run.out;
}

// How well a log's elevation follows the road is the log's own: two fitting logs, one on the
// hills, one on a flat road whose logged elevation wanders by 2 m (grades of up to 1.6 % the road
// does not have), and a held-out log whose elevation wanders the same way. The hills are taken
// from the first log's elevation at their own scale, none from the second's, and the held-out
// log, which keeps the flat road, cannot refute them.
TEST(DiagnoseLogs, EachLogsElevationIsTakenAsFarAsItsOwnTorqueAndAccelerometerBearItOut) {
  const ScratchDirectory dir;
  const TruthLog hilly = make_log(dir, "hilly", "udds", 500, {.hill = true});
  const TruthLog wander = make_log(dir, "wander", "hwfet", 300, {.wander_m = 2.0});
  const TruthLog held = make_log(dir, "held", "udds", 300, {.wander_m = 2.0});
  const auto run = diagnose_i3(dir, {"--recording", hilly.log, "--recording", wander.log, "--holdout", held.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  const std::string grade = found_effect(json, "grade_profile");
  ASSERT_FALSE(grade.empty()) << run.out;
  EXPECT_NEAR(json_number(grade, {"parameters", "scale[hilly.csv]"}), 1.0, 0.15) << run.out;
  EXPECT_NEAR(json_number(grade, {"parameters", "scale[wander.csv]"}), 0.0, 0.15) << run.out;
  EXPECT_NE(run.out.find("fitted per recording"), std::string::npos) << run.out;
}

// A map that says the torque column must not drive the shaft (`drive_shaft = false`: a torque the
// car estimates poorly) keeps the model whole: the model's own torque drives the pack, and the
// hill the model lacks shows in the pack's energy as it did before the split (the climbs cost
// more than the descents give back).
TEST(DiagnoseLogs, ATorqueThatMayNotDriveTheShaftLeavesTheModelWhole) {
  const ScratchDirectory dir;
  const TruthLog hilly = make_log(dir, "hilly", "udds", 400, {.hill = true});
  std::string map = read_file(source_path("models/maps/bmw_i3_log.toml"));
  const std::string torque = "\"motor.tau\" = { column = \"Motor Torque [Nm]\" }";
  ASSERT_NE(map.find(torque), std::string::npos);
  map.replace(map.find(torque), torque.size(), "\"motor.tau\" = { column = \"Motor Torque [Nm]\", drive_shaft = false }");
  std::ofstream(dir.file("whole.toml")) << map;
  const auto run = run_lever({"diagnose", source_path("models/bmw_i3.toml"), "--map", dir.file("whole.toml"), "--recording",
                              hilly.log, "--report", dir.file("out")});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  // split, the same log's pack energy is within 0.2 % (AHillTheModelLacksShowsInTheTorqueAndNotInThePack)
  EXPECT_GT(json_number(json, {"baseline", hilly.log, "battery_energy_error_pct"}), 2.0) << run.out;
}

// Where the recorded torque is missing (a gap, an excluded defect), the shaft takes the model's
// own command: the truth is the model as written, so the pack's energy stays the truth's (the
// recorded table alone would bridge the 40 s with a straight line between its ends).
TEST(DiagnoseLogs, AGapInTheRecordedTorqueIsBridgedByTheModelsCommand) {
  const ScratchDirectory dir;
  const TruthLog log = make_log(dir, "gap", "hwfet", 300, {});
  rewrite_column(log.log, 3, 100.0, 140.0, [](const std::string&) { return std::string(); });  // Motor Torque [Nm]
  const auto run = diagnose_i3(dir, {"--recording", log.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  EXPECT_LT(std::abs(json_number(json, {"baseline", log.log, "battery_energy_error_pct"})), 0.1) << run.out;
  EXPECT_NE(json.find("\"verdicts\": []"), std::string::npos) << run.out;  // and no effect is invented for it
}

// A winter trip that also carried 120 kg (the dataset's winter trips carried 60-160 kg), fitted
// alone with a summer trip held out that carried none. The log measures the motor torque, so the
// pack is driven by the shaft as recorded: the heater is fitted from the electrical channels and
// takes none of the payload's energy (before the split it took 161 W/K against 150). The payload
// itself now shows in the torque alone, and 120 kg over 600 s of UDDS is below what that proves
// beyond the model's 5 % mass tolerance (delta BIC about -1.5): the 200 kg test above finds one.
// The shared mass_error, which would load the summer car too, is not named.
TEST(DiagnoseLogs, AHeaterBesideAPayloadTakesNoneOfItsEnergy) {
  const ScratchDirectory dir;
  constexpr double kPayload = 120.0;
  const TruthLog winter = make_log(dir, "winter", "udds", 600, {.ambient_c = 2.0, .payload_kg = kPayload});
  const TruthLog summer = make_log(dir, "summer", "hwfet", 300, {});
  const auto run = diagnose_i3(dir, {"--recording", winter.log, "--holdout", summer.log});
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const std::string json = read_file(dir.file("out/diagnosis.json"));
  const std::string heater = found_effect(json, "ambient_load");
  ASSERT_FALSE(heater.empty()) << run.out;
  EXPECT_NEAR(json_number(heater, {"parameters", "G_heat"}), kGHeat, 0.03 * kGHeat) << run.out;
  EXPECT_NEAR(json_number(heater, {"energy_J", winter.log}), winter.heater_J, 0.03 * winter.heater_J);
  EXPECT_TRUE(found_effect(json, "mass_error").empty()) << run.out;
}

// The i3 with `truth`'s regeneration caps, fitted on a 500 s US06 and held out on a 300 s UDDS,
// whose hardest stops (1.5 m/s^2) reach the caps too; diagnosis.json into `json`.
lever::test::CliRun diagnose_regeneration(const ScratchDirectory& dir, const Truth& truth, std::string& json) {
  const TruthLog city = make_log(dir, "us06", "us06", 500, truth);
  const TruthLog held = make_log(dir, "udds", "udds", 300, truth);
  auto run = diagnose_i3(dir, {"--recording", city.log, "--holdout", held.log});
  if (run.exit_code == 0) json = read_file(dir.file("out/diagnosis.json"));
  return run;
}

// A regeneration cap below the motor's own limit: 600 N*m at the axle, 0.13 g of braking for the
// i3 (the real trips' lift-off regeneration stops near 840 N*m, 87 N*m at the motor). The model's
// cap, at the motor's limit, binds in no braking the model asks for, so its sensitivity there is
// zero and the linear step cannot leave it; diagnose probes it along its range instead.
TEST(DiagnoseLogs, ARegenerationCapTheModelNeverReachesIsFoundByProbing) {
  const ScratchDirectory dir;
  constexpr double kCap = 600.0;
  std::string json;
  const auto run = diagnose_regeneration(dir, {.regen_cap = kCap}, json);
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  ASSERT_NE(json.find("\"verdict\": {\"effect\": \"regen_limit\""), std::string::npos) << run.out;
  EXPECT_NEAR(json_number(json, {"verdict", "parameters", "tau_abs"}), kCap, 0.1 * kCap) << run.out;
}

// A pack that takes less charging power than the model's: the regeneration capped at 20 kW at the
// wheels at any speed, as the winter trip's 18.5 kW into the pack at 4 C (bench/README.md). The
// torque cap stays the motor's own. Neither cap binds in the model as written, so both are probed;
// the torque cap's probes do not pass the screen, the power cap's do.
TEST(DiagnoseLogs, ARegenerationPowerCapIsFoundByProbing) {
  const ScratchDirectory dir;
  constexpr double kPower = 20e3;
  std::string json;
  const auto run = diagnose_regeneration(dir, {.regen_power = kPower}, json);
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  ASSERT_NE(json.find("\"verdict\": {\"effect\": \"regen_limit\""), std::string::npos) << run.out;
  EXPECT_NEAR(json_number(json, {"verdict", "parameters", "P_max"}), kPower, 0.1 * kPower) << run.out;
  // the torque cap is the truth's, the motor's own limit at the axle: left as written
  EXPECT_DOUBLE_EQ(json_number(json, {"verdict", "parameters", "tau_abs"}), 250 * 9.665) << run.out;
  // and nothing else stands in for a cap half fitted (a loss level, with the torque cap probed first)
  EXPECT_NE(run.out.find("with regen_limit in the model:"), std::string::npos) << run.out;
}

}  // namespace
