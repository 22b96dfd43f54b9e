// Foreign logs read through a column map (--map, docs/diagnose.md "Foreign logs: --map"): logs in
// the format of the TU Munich BMW i3 dataset (';', Latin-1 degree signs, a header typo, discharge
// current negative), made here at test time. Expected values are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.hpp"
#include "core/model.hpp"
#include "diagnose/log_import.hpp"
#include "diagnose/log_map.hpp"
#include "diagnose/recording_set.hpp"
#include "support/run_lever.hpp"
#include "support/signal_table.hpp"

namespace {

using lever::InputError;
using lever::diagnose::LogMap;
using lever::diagnose::read_log_map;
using lever::diagnose::read_mapped_recording;
using lever::diagnose::Recording;
using lever::diagnose::RecordingColumn;
using lever::test::run_lever;
using lever::test::ScratchDirectory;
using lever::test::source_path;

// Written byte for byte: the Latin-1 degree sign and CR LF line ends stay as given.
std::string write(const ScratchDirectory& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const RecordingColumn& column(const Recording& rec, const std::string& name) {
  const RecordingColumn* c = rec.find(name);
  if (!c) throw std::out_of_range("no column " + name);
  return *c;
}

const RecordingColumn& context(const Recording& rec, const std::string& name) {
  const RecordingColumn* c = rec.find_context(name);
  if (!c) throw std::out_of_range("no context " + name);
  return *c;
}

// Three rows of a trip in the dataset's own layout: ';', Latin-1 "°" (byte 0xB0), CR LF, a column
// with no unit and a trailing space, the header typo "max. SoC [%)".
const std::string kTrip =
    "Time [s];Velocity [km/h];Elevation [m];Motor Torque [Nm];Regenerative Braking Signal ;"
    "Battery Voltage [V];Battery Current [A];Battery Temperature [\xB0""C];SoC [%];max. SoC [%);"
    "Ambient Temperature [\xB0""C]\r\n"
    "0;0;576;0;0;391.4;-1.5;19;86.2;89.5;22\r\n"
    "0.1;36;576.5;40;0;390;-12.5;19.5;86.1;89.5;22\r\n"
    "0.2;72;577;-20;1;392;8;20;;89.5;21.5\r\n";

TEST(LogImport, ReadsATripOfTheDatasetThroughTheShippedMap) {
  const ScratchDirectory dir;
  const LogMap map = read_log_map(source_path("models/maps/bmw_i3_log.toml"));
  const Recording rec = read_mapped_recording(write(dir, "trip.csv", kTrip), map);
  EXPECT_EQ(rec.time, (std::vector<double>{0.0, 0.1, 0.2}));
  ASSERT_EQ(rec.columns.size(), 7u);  // in the map's order; the optional accelerometer is not in this log
  EXPECT_EQ(rec.columns[0].name, "cycle.v_target");
  EXPECT_EQ(rec.columns[6].name, "motor.tau");
  // 36 km/h = 10 m/s, 72 km/h = 20 m/s; the same log column feeds two variables
  EXPECT_DOUBLE_EQ(column(rec, "cycle.v_target").values[1], 10.0);
  EXPECT_DOUBLE_EQ(column(rec, "body.v").values[2], 20.0);
  EXPECT_DOUBLE_EQ(column(rec, "battery.v").values[1], 390.0);
  // scale -1: discharging (-12.5 A in the log) is a positive pack current
  EXPECT_DOUBLE_EQ(column(rec, "battery.i").values[1], 12.5);
  EXPECT_DOUBLE_EQ(column(rec, "battery.i").values[2], -8.0);
  // 86.2 % = 0.862; an empty cell is a missing sample
  EXPECT_DOUBLE_EQ(column(rec, "battery.SOC").values[0], 0.862);
  EXPECT_TRUE(std::isnan(column(rec, "battery.SOC").values[2]));
  // the Latin-1 header matches the map's UTF-8 "°C"; 19.5 C = 292.65 K
  EXPECT_DOUBLE_EQ(column(rec, "battery.T").values[1], 292.65);
  EXPECT_EQ(rec.mapped_from.at("battery.T").log_column, "Battery Temperature [\u00B0C]");
  EXPECT_EQ(column(rec, "battery.T").header_column, 8);
  EXPECT_DOUBLE_EQ(column(rec, "motor.tau").values[2], -20.0);
  // context: named by the map's keys, SI
  ASSERT_EQ(rec.context.size(), 2u);
  EXPECT_DOUBLE_EQ(context(rec, "elevation").values[2], 577.0);
  EXPECT_DOUBLE_EQ(context(rec, "T_ambient").values[2], 294.65);  // 21.5 C
}

TEST(LogImport, AHeaderTypoStillMatchesByNameAndKeepsItsUnit) {
  const ScratchDirectory dir;
  const LogMap map = read_log_map(write(dir, "map.toml",
                                        "[log]\ntime = \"Time [s]\"\n"
                                        "[columns]\n\"battery.SOC\" = { column = \"max. SoC [%]\" }\n"
                                        "\"body.v\" = { column = \"velocity\" }\n"));  // name only, any case
  const Recording rec = read_mapped_recording(write(dir, "trip.csv", kTrip), map);
  EXPECT_EQ(rec.mapped_from.at("battery.SOC").log_column, "max. SoC [%)");
  EXPECT_DOUBLE_EQ(column(rec, "battery.SOC").values[0], 0.895);  // 89.5 %
  EXPECT_DOUBLE_EQ(column(rec, "body.v").values[1], 10.0);      // 36 km/h
}

TEST(LogImport, UnitScaleAndOffsetFromTheMap) {
  const ScratchDirectory dir;
  // the log writes tenths of a degree Celsius under no unit: unit degC, scale 0.1; the voltage in kV, 0.5 kV low
  const LogMap map = read_log_map(write(dir, "map.toml",
                                        "[log]\ntime = \"t\"\n"
                                        "[columns]\n\"battery.T\" = { column = \"temp\", unit = \"degC\", scale = 0.1 }\n"
                                        "\"battery.v\" = { column = \"u\", unit = \"kV\", offset = 0.5 }\n"));
  const Recording rec = read_mapped_recording(write(dir, "log.csv", "t [ms],temp,u\n0,250,1\n500,-100,0.25\n"), map);
  EXPECT_EQ(rec.time, (std::vector<double>{0.0, 0.5}));  // ms from the header
  EXPECT_DOUBLE_EQ(column(rec, "battery.T").values[0], 298.15);  // 25.0 C
  EXPECT_DOUBLE_EQ(column(rec, "battery.T").values[1], 263.15);  // -10.0 C
  EXPECT_DOUBLE_EQ(column(rec, "battery.v").values[0], 1500.0);  // (1 + 0.5) kV
  EXPECT_DOUBLE_EQ(column(rec, "battery.v").values[1], 750.0);
}

// The same log written with `separator` (and no unit in brackets for the speed, the map's instead).
std::string log_with(char separator) {
  std::string text = "# exported by a logger\nTime [s],Speed,Pack Voltage [V]\n0,36,400\n1,54,398\n";
  for (char& c : text)
    if (c == ',') c = separator;
  return text;
}

TEST(LogImport, TabCommaAndSemicolonSeparatorsAreDetected) {
  const ScratchDirectory dir;
  const std::string map_path = write(dir, "map.toml",
                                     "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                     "\"body.v\" = { column = \"Speed\", unit = \"km/h\" }\n"
                                     "\"battery.v\" = { column = \"Pack Voltage [V]\" }\n");
  const LogMap map = read_log_map(map_path);
  for (const char separator : {'\t', ',', ';'}) {
    const Recording rec = read_mapped_recording(write(dir, "log.csv", log_with(separator)), map);
    EXPECT_EQ(rec.header_line, 2);
    EXPECT_DOUBLE_EQ(column(rec, "body.v").values[1], 15.0) << int(separator);  // 54 km/h
    EXPECT_DOUBLE_EQ(column(rec, "battery.v").values[1], 398.0) << int(separator);
  }
}

TEST(LogImport, AnExplicitSeparatorIsUsedAsWritten) {
  const ScratchDirectory dir;
  const LogMap map = read_log_map(write(dir, "map.toml",
                                        "[log]\nseparator = \";\"\ntime = \"Time [s]\"\n[columns]\n"
                                        "\"battery.v\" = { column = \"Pack Voltage [V]\" }\n"));
  EXPECT_EQ(map.separator, ';');
  const Recording rec = read_mapped_recording(write(dir, "log.csv", log_with(';')), map);
  EXPECT_DOUBLE_EQ(column(rec, "battery.v").values[0], 400.0);
}

TEST(LogImport, UnmappedColumnsAreIgnoredAndListedOnceInANote) {
  const ScratchDirectory dir;
  const LogMap map = read_log_map(write(dir, "map.toml",
                                        "[log]\ntime = \"Time [s]\"\nignore = [\"Elevation [m]\"]\n[columns]\n"
                                        "\"body.v\" = { column = \"Velocity [km/h]\" }\n"));
  const std::string a = write(dir, "a.csv", kTrip), b = write(dir, "b.csv", kTrip);
  const Recording rec = read_mapped_recording(a, map);
  ASSERT_EQ(rec.columns.size(), 1u);
  EXPECT_TRUE(rec.context.empty());
  const auto unmapped = lever::diagnose::unmapped_log_columns(a, map);
  // 11 columns less the time, the velocity and the ignored elevation
  ASSERT_EQ(unmapped.size(), 8u);
  EXPECT_EQ(unmapped.front(), "Motor Torque [Nm]");
  EXPECT_EQ(unmapped.back(), "Ambient Temperature [\u00B0C]");
  const std::string note = lever::diagnose::unmapped_columns_note({a, b}, map);
  EXPECT_EQ(std::count(note.begin(), note.end(), '\n'), 1) << note;  // two logs alike: one note
  EXPECT_TRUE(contains(note, a + ", " + b)) << note;
  EXPECT_TRUE(contains(note, "8 log columns")) << note;
  EXPECT_FALSE(contains(note, "Elevation")) << note;
}

// An optional entry (the shipped map's accelerometer) is read where the log has its column and
// left out, with a note, where it does not (a required one the log lacks stays an error:
// AMissingColumnNamesTheLogHeaderLineAndCloseNames). The new keys' bad values are named.
TEST(LogImport, AnOptionalColumnALogLacksIsLeftOutWithANote) {
  const ScratchDirectory dir;
  const LogMap map = read_log_map(write(dir, "map.toml",
                                        "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                        "\"body.v\" = { column = \"Velocity [km/h]\" }\n"
                                        "\"body.a_long\" = { column = \"Longitudinal Acceleration [m/s^2]\", optional = true }\n"));
  const std::string without = write(dir, "without.csv", kTrip);
  const std::string with = write(dir, "with.csv", "Time [s];Velocity [km/h];Longitudinal Acceleration [m/s^2]\n"
                                                  "0;0;0.25\n0.1;36;-1.5\n");
  const Recording lacking = read_mapped_recording(without, map);
  ASSERT_EQ(lacking.columns.size(), 1u);
  EXPECT_EQ(lacking.find("body.a_long"), nullptr);
  const Recording having = read_mapped_recording(with, map);
  EXPECT_DOUBLE_EQ(column(having, "body.a_long").values[1], -1.5);
  const std::string note = lever::diagnose::unmapped_columns_note({without, with}, map);
  EXPECT_TRUE(contains(note, without + " lacks the optional column 'Longitudinal Acceleration [m/s^2]' (body.a_long)")) << note;
  EXPECT_FALSE(contains(note, with + " lacks")) << note;
  const auto bad = [&](const std::string& entry) {
    try {
      read_log_map(write(dir, "bad.toml", "[log]\ntime = \"Time [s]\"\n[columns]\n\"body.v\" = " + entry + "\n"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(contains(bad("{ column = \"Velocity [km/h]\", optional = 1 }"), "optional must be true or false"));
  EXPECT_TRUE(contains(bad("{ column = \"Velocity [km/h]\", lowpass = \"10 kg\" }"), "is not a time"));
  EXPECT_TRUE(contains(bad("{ column = \"Velocity [km/h]\", lowpass = 0 }"), "must be a time above 0"));
  EXPECT_TRUE(contains(bad("{ column = \"Velocity [km/h]\", drive_shaft = \"no\" }"), "drive_shaft must be true or false"));
  EXPECT_FALSE(read_log_map(write(dir, "shaft.toml", "[log]\ntime = \"Time [s]\"\n[columns]\n\"motor.tau\" = { column = "
                                                     "\"Motor Torque [Nm]\", drive_shaft = false }\n"))
                   .columns.front()
                   .drive_shaft);
}

// `lowpass` (a time with its unit, or seconds): the column is read as written, and filtered once
// its recording defects are excluded (read_checked_recording); the others stay as written.
TEST(LogImport, ALowpassColumnIsFilteredAfterReading) {
  const ScratchDirectory dir;
  const LogMap map = read_log_map(write(dir, "map.toml",
                                        "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                        "\"body.v\" = { column = \"Velocity [km/h]\" }\n"
                                        "\"body.a_long\" = { column = \"Longitudinal Acceleration [m/s^2]\", lowpass = \"0.1 min\" }\n"));
  const std::string log =
      write(dir, "log.csv", "Time [s];Velocity [km/h];Longitudinal Acceleration [m/s^2]\n0;0;0\n6;36;1\n");
  const Recording as_written = read_mapped_recording(log, map);
  EXPECT_DOUBLE_EQ(column(as_written, "body.a_long").lowpass_s, 6.0);
  EXPECT_DOUBLE_EQ(column(as_written, "body.a_long").values[1], 1.0);
  std::vector<lever::diagnose::RecordingDefect> defects;
  const Recording rec = lever::diagnose::read_checked_recording(log, &map, defects);
  EXPECT_TRUE(defects.empty());
  const double a = 1.0 - std::exp(-1.0);  // one step of 6 s at 6 s, forward then backward
  EXPECT_NEAR(column(rec, "body.a_long").values[1], a, 1e-12);
  EXPECT_NEAR(column(rec, "body.a_long").values[0], a * (1.0 - a), 1e-12);
  EXPECT_DOUBLE_EQ(column(rec, "body.v").values[1], 10.0);
}

TEST(LogImport, LatinOneHeadersAreReadWhenTheMapSaysSoOrAuto) {
  const ScratchDirectory dir;
  const std::string log = write(dir, "log.csv", "Time [s];T [\xB0""C]\n0;20\n1;21\n");
  const auto map_for = [&](const std::string& encoding) {
    return read_log_map(write(dir, "map_" + encoding + ".toml",
                              "[log]\nencoding = \"" + encoding + "\"\ntime = \"Time [s]\"\n[columns]\n"
                              "\"battery.T\" = { column = \"T [°C]\" }\n"));
  };
  EXPECT_DOUBLE_EQ(column(read_mapped_recording(log, map_for("latin-1")), "battery.T").values[1], 294.15);
  EXPECT_DOUBLE_EQ(column(read_mapped_recording(log, map_for("auto")), "battery.T").values[1], 294.15);
  try {
    read_mapped_recording(log, map_for("utf-8"));
    ADD_FAILURE() << "a Latin-1 header read as UTF-8";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, log);
    EXPECT_EQ(e.where().line, 1);
    EXPECT_TRUE(contains(e.what(), "UTF-8")) << e.what();
  }
}

// The error reading `log_text` through `map_text` throws.
InputError import_error(const ScratchDirectory& dir, const std::string& map_text, const std::string& log_text) {
  try {
    read_mapped_recording(write(dir, "log.csv", log_text), read_log_map(write(dir, "map.toml", map_text)));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for the map:\n" << map_text;
  return InputError("none");
}

TEST(LogImportErrors, AMissingColumnNamesTheLogHeaderLineAndCloseNames) {
  const ScratchDirectory dir;
  const InputError e = import_error(dir,
                                    "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                    "\"battery.i\" = { column = \"Battery Curent [A]\" }\n",
                                    "# logger v2\n" + kTrip);
  EXPECT_EQ(e.where().file, dir.file("log.csv"));
  EXPECT_EQ(e.where().line, 2);  // the header, under the comment
  EXPECT_TRUE(contains(e.what(), "'Battery Curent [A]'")) << e.what();
  EXPECT_TRUE(contains(e.what(), "Battery Current [A]")) << e.what();  // the close name
  EXPECT_TRUE(contains(e.what(), "battery.i")) << e.what();
  EXPECT_TRUE(contains(e.what(), dir.file("map.toml") + ":4")) << e.what();  // the map entry
}

TEST(LogImportErrors, ABadUnitInTheMapNamesItsLineAndColumn) {
  const ScratchDirectory dir;
  const std::string map = write(dir, "map.toml",
                                "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                "\"body.v\" = { column = \"Velocity [km/h]\", unit = \"furlong/fortnight\" }\n");
  try {
    read_log_map(map);
    ADD_FAILURE() << "no error for a unit that does not parse";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, map);
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 49);  // the unit's string
    EXPECT_TRUE(contains(e.what(), "furlong")) << e.what();
  }
}

TEST(LogImportErrors, ABadUnitInTheHeaderNamesTheLogLineAndColumn) {
  const ScratchDirectory dir;
  const InputError e = import_error(dir, "[log]\ntime = \"t\"\n[columns]\n\"body.v\" = { column = \"speed\" }\n",
                                    "t;x;speed [leagues/h]\n0;1;2\n1;1;2\n");
  EXPECT_EQ(e.where().file, dir.file("log.csv"));
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().column, 3);
  EXPECT_TRUE(contains(e.what(), "leagues")) << e.what();
}

TEST(LogImportErrors, UnknownMapKeysAndAMissingTimeAreNamed) {
  const ScratchDirectory dir;
  const auto map_error = [&](const std::string& text) {
    try {
      read_log_map(write(dir, "map.toml", text));
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return InputError("none");
  };
  const InputError unknown = map_error("[log]\ntime = \"t\"\n[columns]\n\"body.v\" = { column = \"v\", factor = 2 }\n");
  EXPECT_EQ(unknown.where().line, 4);
  EXPECT_TRUE(contains(unknown.what(), "'factor'")) << unknown.what();
  const InputError no_time = map_error("[log]\nseparator = \";\"\n[columns]\n");
  EXPECT_EQ(no_time.where().line, 1);
  EXPECT_TRUE(contains(no_time.what(), "time")) << no_time.what();
}

TEST(LogImportErrors, AMappedVariableTheModelLacksIsCaughtAtTheMapEntry) {
  const ScratchDirectory dir;
  const std::string map = write(dir, "map.toml",
                                "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                "\"cycle.v_target\" = { column = \"Velocity [km/h]\" }\n"
                                "\"cycle.s_targt\" = { column = \"Elevation [m]\" }\n");
  const Recording rec = read_mapped_recording(write(dir, "trip.csv", kTrip), read_log_map(map));
  const auto model = lever::load_model(lever::test::test_model("summary_cycle.toml"));
  try {
    lever::diagnose::check_against_model(rec, model->system, model->observable_variables());
    ADD_FAILURE() << "no error for a variable the model does not have";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, map);
    EXPECT_EQ(e.where().line, 5);
    EXPECT_TRUE(contains(e.what(), "'cycle.s_targt'")) << e.what();
    EXPECT_TRUE(contains(e.what(), "cycle.s_target")) << e.what();  // the close name
  }
}

TEST(LogImport, ARecordingSetReadsEveryRecordingThroughTheMap) {
  const ScratchDirectory dir;
  const std::string map = write(dir, "map.toml",
                                "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                "\"cycle.v_target\" = { column = \"Velocity [km/h]\" }\n");
  const lever::diagnose::RecordingSet set(lever::test::test_model("summary_cycle.toml"),
                                          {write(dir, "a.csv", kTrip), write(dir, "b.csv", kTrip)}, map);
  ASSERT_EQ(set.recordings().size(), 2u);
  EXPECT_DOUBLE_EQ(set.recordings()[1].find("cycle.v_target")->values[2], 20.0);  // 72 km/h
}

// A ramp 0 -> 72 km/h over 10 s in the dataset's layout: the cycle's target reaches 20 m/s and the
// distance it asks for is 1/2 * 20 m/s * 10 s = 100 m.
const std::string kRamp =
    "Time [s];Velocity [km/h];Battery Temperature [\xB0""C]\r\n"
    "0;0;20\r\n2.5;18;20\r\n5;36;20\r\n7.5;54;20\r\n10;72;20\r\n";
const std::string kRampMap = "[log]\ntime = \"Time [s]\"\n[columns]\n\"cycle.v_target\" = { column = \"Velocity [km/h]\" }\n";

TEST(LogImport, SimulateDrivesTheCycleFromTheMappedVelocity) {
  const ScratchDirectory dir;
  const auto run = run_lever({"simulate", lever::test::test_model("summary_cycle.toml"), "--cycle",
                              write(dir, "ramp.csv", kRamp), "--map", write(dir, "map.toml", kRampMap), "-o",
                              dir.file("out.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(contains(run.err, "1 log column the map does not read is ignored: Battery Temperature")) << run.err;
  const auto table = lever::test::read_signal_csv(dir.file("out.csv"));
  EXPECT_DOUBLE_EQ(table.time().back(), 10.0);  // the log's end, not the netlist's 5 s
  EXPECT_NEAR(lever::test::interpolate(table.time(), table.column("cycle.v_target"), 5.0), 10.0, 1e-9);
  EXPECT_NEAR(table.column("cycle.v_target").back(), 20.0, 1e-9);
  EXPECT_NEAR(table.column("cycle.s_target").back(), 100.0, 1e-4);
}

// lever check-log reads a log as diagnose does: what each channel is read from, and the defects
// (here a logger that stopped for 3 s) that diagnose would exclude.
TEST(LogImport, CheckLogListsTheChannelsReadAndTheDefectsDiagnoseWouldExclude) {
  const ScratchDirectory dir;
  std::string log = kTrip.substr(0, kTrip.find("\r\n") + 2);
  for (int k = 0; k < 40; ++k) {
    const double t = k < 20 ? 0.1 * k : 5.0 + 0.1 * (k - 20);  // no sample from 1.9 s to 5.0 s
    log += std::to_string(t) + ";" + std::to_string(30 + k % 3) + ";576;40;0;390;-12.5;19.5;86.1;89.5;22\r\n";
  }
  const auto run = run_lever({"check-log", "--map", source_path("models/maps/bmw_i3_log.toml"), write(dir, "trip.csv", log)});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "trip.csv: 40 samples, 0.0-6.9 s")) << run.out;
  EXPECT_TRUE(contains(run.out, "battery.i                100.0 % present  <- 'Battery Current [A]' in A")) << run.out;
  EXPECT_TRUE(contains(run.out, "context  elevation")) << run.out;
  EXPECT_TRUE(contains(run.out, "trip.csv: 1 recording defect excluded")) << run.out;
  EXPECT_TRUE(contains(run.out, "time: gap 1.9-5.0 s")) << run.out;
  EXPECT_TRUE(contains(run.err, "lacks the optional column 'Longitudinal Acceleration [m/s^2]'")) << run.err;

  const auto bad = run_lever({"check-log", "--map", source_path("models/maps/bmw_i3_log.toml"),
                              write(dir, "short.csv", "Time [s];Velocity [km/h]\n0;0\n0.1;1\n")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "short.csv:1")) << bad.err;
}

TEST(LogImportErrors, AMissingColumnExitsWithTwoFromTheCommandLine) {
  const ScratchDirectory dir;
  const std::string log = write(dir, "ramp.csv", kRamp);
  const auto run = run_lever({"simulate", lever::test::test_model("summary_cycle.toml"), "--cycle", log, "--map",
                              write(dir, "map.toml", "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                                     "\"cycle.v_target\" = { column = \"Speed [km/h]\" }\n")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(contains(run.err, log + ":1")) << run.err;
  EXPECT_TRUE(contains(run.err, "'Speed [km/h]'")) << run.err;
  EXPECT_TRUE(contains(run.err, "Velocity [km/h]")) << run.err;
}

TEST(LogImportErrors, SimulateWithAMapButNoCycleOutputSaysWhatToMap) {
  const ScratchDirectory dir;
  const auto run = run_lever({"simulate", lever::test::test_model("summary_cycle.toml"), "--cycle",
                              write(dir, "ramp.csv", kRamp), "--map",
                              write(dir, "map.toml", "[log]\ntime = \"Time [s]\"\n[columns]\n"
                                                     "\"cycle.s_target\" = { column = \"Velocity [km/h]\" }\n")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(contains(run.err, "cycle.v_target")) << run.err;
}

}  // namespace
