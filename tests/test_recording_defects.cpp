// Recording defects (docs/diagnose.md, "Recording defects"): synthetic 10 Hz trips made here, with
// the noise, quantization and standstills of a real log, into which each kind of defect is
// inserted at a known place. The expected spans are where the test put them; a clean trip of every
// kind of channel must give no defect at all (a false alarm would be reported as the recording's
// fault and its samples thrown away).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "core/units.hpp"
#include "diagnose/log_import.hpp"
#include "diagnose/log_map.hpp"
#include "diagnose/lowpass.hpp"
#include "diagnose/recording_defects.hpp"
#include "diagnose/recording_set.hpp"
#include "support/run_lever.hpp"

namespace {

using lever::diagnose::describe_defects;
using lever::diagnose::exclude_defects;
using lever::diagnose::find_defects;
using lever::diagnose::Recording;
using lever::diagnose::RecordingColumn;
using lever::diagnose::RecordingDefect;

constexpr double kStep = 0.1;      // s, 10 Hz
constexpr double kDuration = 600;  // s

double quantized(double x, double quantum) { return std::round(x / quantum) * quantum; }

// The true speed [km/h] of a city-and-road trip: standing 20 s, up to 50 km/h, a stop of 60 s
// standing still from 120 s, up to 90 km/h with gentle speed changes, down to a stop at 560 s.
double true_speed(double t) {
  const auto ramp = [](double t, double t0, double t1, double v0, double v1) {
    const double s = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    return v0 + (v1 - v0) * (0.5 - 0.5 * std::cos(M_PI * s));
  };
  if (t < 20) return 0;
  if (t < 100) return ramp(t, 20, 40, 0, 50) + 3 * std::sin(t / 7);
  if (t < 120) return ramp(t, 100, 120, 50 + 3 * std::sin(100 / 7.0), 0);
  if (t < 180) return 0;  // standing still for 60 s
  if (t < 540) return ramp(t, 180, 215, 0, 90) + 6 * std::sin((t - 180) / 23) * std::min(1.0, (t - 180) / 60);
  if (t < 560) return ramp(t, 540, 560, 90 + 6 * std::sin(360 / 23.0), 0);
  return 0;
}

RecordingColumn column(const std::string& name, const std::string& unit_text, const std::vector<double>& written) {
  RecordingColumn c;
  c.name = name;
  c.unit_text = unit_text;
  c.unit = lever::parse_unit(unit_text);
  for (double w : written) c.values.push_back(w * c.unit.scale + c.unit.offset);
  return c;
}

// A clean trip as a logger writes it, in SI: speed with wheel-sensor noise (exactly 0 standing
// still) in 0.01 km/h, a current following the tractive power with noise in 0.1 A steps, the
// voltage sagging with it in 0.01 V steps, a torque, the SOC counted from the current in 0.1 %
// steps, the battery temperature in 0.5 K steps, and a map's elevation: straight lines between
// map points every 20 s, in 0.01 m.
Recording clean_trip(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  Recording rec;
  rec.file = "trip.csv";
  std::vector<double> speed, current, voltage, torque, soc, temperature, elevation;
  double charge = 0.8 * 60 * 3600;  // A s
  for (std::size_t k = 0; k * kStep <= kDuration; ++k) {
    const double t = double(k) * kStep;
    rec.time.push_back(t);
    const double v = true_speed(t) / 3.6, a = (true_speed(t + 0.5) - true_speed(t - 0.5)) / 3.6;
    const bool standing = true_speed(t) == 0;
    speed.push_back(standing ? 0.0 : std::max(0.0, quantized(true_speed(t) + 0.08 * normal(rng), 0.01)));
    const double force = 1400 * a + 150 + 0.4 * v * v;
    const double i = force * v / 370 + 1.5 + (standing ? 0.03 : 1.2) * normal(rng);
    current.push_back(quantized(i, 0.1));
    voltage.push_back(quantized(392 - 0.08 * i + 0.05 * normal(rng), 0.01));
    torque.push_back(quantized(force * 0.33 / 9.7 + (standing ? 0 : 0.8 * normal(rng)), 0.01));
    charge -= i * kStep;
    soc.push_back(quantized(100 * charge / (60 * 3600), 0.1));
    temperature.push_back(quantized(20 + 2 * t / kDuration, 0.5));
    const double map_point = std::floor(t / 20) * 20, share = (t - map_point) / 20;
    const auto map_height = [](double s) { return 520 + 15 * std::sin(s / 90) + 4 * std::sin(s / 31); };
    elevation.push_back(quantized(map_height(map_point) * (1 - share) + map_height(map_point + 20) * share, 0.01));
  }
  rec.columns = {column("body.v", "km/h", speed),         column("battery.i", "A", current),
                 column("battery.v", "V", voltage),       column("motor.tau", "N*m", torque),
                 column("battery.SOC", "%", soc),         column("battery.T", "C", temperature)};
  rec.context = {column("elevation", "m", elevation)};
  return rec;
}

std::vector<double>& values(Recording& rec, const std::string& name) {
  for (auto* columns : {&rec.columns, &rec.context})
    for (RecordingColumn& c : *columns)
      if (c.name == name) return c.values;
  throw std::out_of_range(name);
}

std::size_t index_at(double t) { return static_cast<std::size_t>(std::lround(t / kStep)); }

// A logger filling a dropout: samples [first, end) on the line between the samples around them,
// rounded to the channel's quantum (in SI).
void fill_by_interpolation(std::vector<double>& x, std::size_t first, std::size_t end, double quantum) {
  const double from = x[first - 1], to = x[end];
  for (std::size_t k = first; k < end; ++k)
    x[k] = quantized(from + (to - from) * double(k - first + 1) / double(end - first + 1), quantum);
}

std::string describe(const std::vector<RecordingDefect>& defects) { return describe_defects("trip.csv", defects); }

std::vector<RecordingDefect> of_kind(const std::vector<RecordingDefect>& defects, const std::string& kind,
                                     const std::string& channel) {
  std::vector<RecordingDefect> out;
  for (const RecordingDefect& d : defects)
    if (d.kind == kind && d.channel == channel) out.push_back(d);
  return out;
}

// The one defect of `kind` on `channel`, spanning [t_start, t_end] within two samples.
void expect_found(const std::vector<RecordingDefect>& defects, const std::string& kind, const std::string& channel,
                  double t_start, double t_end) {
  const auto found = of_kind(defects, kind, channel);
  ASSERT_EQ(found.size(), 1u) << kind << " on '" << channel << "':\n" << describe(defects);
  EXPECT_NEAR(found[0].t_start, t_start, 2 * kStep + 1e-9) << describe(defects);
  EXPECT_NEAR(found[0].t_end, t_end, 2 * kStep + 1e-9) << describe(defects);
  EXPECT_FALSE(found[0].detail.empty());
}

// Every sample in [t_start, t_end] of `name` is missing after exclude_defects.
void expect_missing(Recording& rec, const std::string& name, double t_start, double t_end) {
  const std::vector<double>& x = values(rec, name);
  for (std::size_t k = 0; k < rec.time.size(); ++k) {
    if (rec.time[k] >= t_start - 1e-9 && rec.time[k] <= t_end + 1e-9) {
      EXPECT_TRUE(std::isnan(x[k])) << name << " at " << rec.time[k];
    }
  }
}

std::size_t missing_count(const Recording& rec) {
  std::size_t n = 0;
  for (auto* columns : {&rec.columns, &rec.context})
    for (const RecordingColumn& c : *columns)
      n += std::count_if(c.values.begin(), c.values.end(), [](double x) { return std::isnan(x); });
  return n;
}

// ---- no false alarms --------------------------------------------------------------------------

TEST(RecordingDefects, CleanTripsOfEveryKindOfChannelGiveNoDefect) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const Recording rec = clean_trip(seed);
    const auto defects = find_defects(rec);
    EXPECT_TRUE(defects.empty()) << "seed " << seed << ":\n" << describe(defects);
  }
}

TEST(RecordingDefects, StandingStillForAMinuteIsNotStuck) {
  Recording rec = clean_trip(3);
  // the trip stands still 120-180 s: the speed is exactly 0, the current and voltage barely move
  const std::size_t first = index_at(121), last = index_at(179);
  for (std::size_t k = first; k <= last; ++k) ASSERT_EQ(values(rec, "body.v")[k], 0.0);
  for (const RecordingDefect& d : find_defects(rec)) EXPECT_NE(d.kind, "stuck") << describe({d});
}

TEST(RecordingDefects, AMapsStraightElevationIsNotInterpolated) {
  Recording rec = clean_trip(4);
  // map points every 20 s: the elevation is a straight line for 20 s at a time, everywhere
  const auto defects = find_defects(rec);
  EXPECT_TRUE(of_kind(defects, "interpolated", "elevation").empty()) << describe(defects);
  EXPECT_TRUE(of_kind(defects, "stuck", "elevation").empty()) << describe(defects);
}

TEST(RecordingDefects, AQuantizedSocHoldingItsLevelWhileDrivingIsNotStuck) {
  Recording rec = clean_trip(5);
  // the SOC holds one 0.1 % level for well over 10 s of driving (at cruise it drops 0.1 % in ~40 s)
  std::size_t longest = 0, run = 1;
  const std::vector<double>& soc = values(rec, "battery.SOC");
  for (std::size_t k = 1; k < soc.size(); ++k) longest = std::max(longest, run = soc[k] == soc[k - 1] ? run + 1 : 1);
  ASSERT_GT(double(longest) * kStep, 30.0);
  EXPECT_TRUE(of_kind(find_defects(rec), "stuck", "battery.SOC").empty());
}

TEST(RecordingDefects, ANoiseFreeDriveTableHoldingACruiseIsNotStuck) {
  Recording rec = clean_trip(12);
  // the drive the model follows, as a simulated recording writes it: the table itself, no noise,
  // here holding 80 km/h exactly for 40 s while the measured speed keeps its noise
  std::vector<double> target;
  for (double t : rec.time) target.push_back(t >= 300 && t < 340 ? 80.0 : true_speed(t));
  rec.columns.push_back(column("cycle.v_target", "km/h", target));
  const auto defects = find_defects(rec);
  EXPECT_TRUE(defects.empty()) << describe(defects);
}

// ---- each kind found, its span and its samples excluded ----------------------------------------

TEST(RecordingDefects, AGapInTimeIsFoundBetweenTheSamplesAroundIt) {
  Recording rec = clean_trip(6);
  // remove 300.0 s to 304.9 s: the samples around the gap are 299.9 s and 305.0 s
  const std::size_t first = index_at(300), end = index_at(305);
  rec.time.erase(rec.time.begin() + std::ptrdiff_t(first), rec.time.begin() + std::ptrdiff_t(end));
  for (auto* columns : {&rec.columns, &rec.context})
    for (RecordingColumn& c : *columns)
      c.values.erase(c.values.begin() + std::ptrdiff_t(first), c.values.begin() + std::ptrdiff_t(end));
  const auto defects = find_defects(rec);
  ASSERT_EQ(defects.size(), 1u) << describe(defects);
  expect_found(defects, "gap", "", 299.9, 305.0);
  EXPECT_EQ(defects[0].samples, 0u);
  exclude_defects(rec, defects);
  EXPECT_EQ(missing_count(rec), 0u);  // the samples around a gap are real
}

TEST(RecordingDefects, OneAndTwoSampleSpikesAreFoundAndExcluded) {
  Recording rec = clean_trip(7);
  values(rec, "battery.i")[index_at(250)] += 60.0;  // one sample, 60 A up during the cruise
  values(rec, "battery.v")[index_at(400)] -= 12.0;  // two samples, 12 V down
  values(rec, "battery.v")[index_at(400.1)] -= 12.0;
  values(rec, "body.v")[index_at(450)] += 20 / 3.6;  // one sample, 20 km/h up
  const auto defects = find_defects(rec);
  EXPECT_EQ(defects.size(), 3u) << describe(defects);
  expect_found(defects, "spike", "battery.i", 250.0, 250.0);
  expect_found(defects, "spike", "battery.v", 400.0, 400.1);
  expect_found(defects, "spike", "body.v", 450.0, 450.0);
  exclude_defects(rec, defects);
  expect_missing(rec, "battery.i", 250.0, 250.0);
  expect_missing(rec, "battery.v", 400.0, 400.1);
  expect_missing(rec, "body.v", 450.0, 450.0);
  EXPECT_EQ(missing_count(rec), 4u);
}

TEST(RecordingDefects, ASpikeOnAStandingCarsQuietCurrentIsFound) {
  Recording rec = clean_trip(8);
  values(rec, "battery.i")[index_at(150)] -= 25.0;  // standing still: the current's local scale is tiny
  const auto defects = find_defects(rec);
  ASSERT_EQ(defects.size(), 1u) << describe(defects);
  expect_found(defects, "spike", "battery.i", 150.0, 150.0);
}

TEST(RecordingDefects, AStretchFilledByInterpolationInSeveralChannelsIsFoundInEach) {
  Recording rec = clean_trip(9);
  // a logger's dropout 195.0-199.9 s (5 s, accelerating onto the road) filled by straight lines
  const std::size_t first = index_at(195), end = index_at(200);
  fill_by_interpolation(values(rec, "battery.i"), first, end, 0.1);
  fill_by_interpolation(values(rec, "battery.v"), first, end, 0.01);
  fill_by_interpolation(values(rec, "motor.tau"), first, end, 0.01);
  fill_by_interpolation(values(rec, "body.v"), first, end, 0.01 / 3.6);
  const auto defects = find_defects(rec);
  for (const std::string name : {"battery.i", "battery.v", "motor.tau", "body.v"})
    expect_found(defects, "interpolated", name, 195.0, 199.9);
  EXPECT_EQ(defects.size(), 4u) << describe(defects);
  exclude_defects(rec, defects);
  for (const std::string name : {"battery.i", "battery.v", "motor.tau", "body.v"})
    expect_missing(rec, name, 195.0, 199.9);
  EXPECT_FALSE(std::isnan(values(rec, "battery.i")[first - 3]));  // the samples well around it stay
  EXPECT_FALSE(std::isnan(values(rec, "battery.i")[end + 2]));
}

TEST(RecordingDefects, ACurrentStuckWhileTheCarDrivesIsFoundAndExcluded) {
  Recording rec = clean_trip(10);
  // frozen at its value at 260.0 s for 30 s (through 289.9 s) while the speed keeps changing
  std::vector<double>& current = values(rec, "battery.i");
  const std::size_t first = index_at(260), end = index_at(290);
  ASSERT_NE(current[first - 1], current[first]);
  std::fill(current.begin() + std::ptrdiff_t(first), current.begin() + std::ptrdiff_t(end), current[first]);
  const auto defects = find_defects(rec);
  ASSERT_EQ(defects.size(), 1u) << describe(defects);
  expect_found(defects, "stuck", "battery.i", 260.0, 289.9);
  EXPECT_EQ(defects[0].samples, end - first);
  exclude_defects(rec, defects);
  expect_missing(rec, "battery.i", 260.0, 289.9);
  EXPECT_EQ(missing_count(rec), end - first);
}

TEST(RecordingDefects, AVoltageStuckWhileTheCarDrivesIsFound) {
  Recording rec = clean_trip(11);
  std::vector<double>& voltage = values(rec, "battery.v");
  const std::size_t first = index_at(420), end = index_at(440);
  std::fill(voltage.begin() + std::ptrdiff_t(first), voltage.begin() + std::ptrdiff_t(end), voltage[first]);
  expect_found(find_defects(rec), "stuck", "battery.v", 420.0, 439.9);
}

// A fill between two close values is slower than one resolution per sample: rounded, it is a
// staircase, which any slow drift also makes. While the car drives a noisy channel does not draw
// one, so it counts there; standing, it does not.
TEST(RecordingDefects, AFillSlowerThanAResolutionPerSampleIsFoundWhereTheCarDrivesOnly) {
  Recording rec = clean_trip(14);
  std::vector<double>& speed = values(rec, "body.v");
  const double quantum = 0.01 / 3.6;  // m/s: the speed logged in 0.01 km/h
  // cruising at 90 +- 6 km/h: the first 20 s stretch whose ends are 0.3 to 1.5 km/h apart
  std::size_t first = index_at(300);
  const std::size_t length = index_at(20);
  while (std::abs(speed[first + length] - speed[first - 1]) < 0.3 / 3.6 ||
         std::abs(speed[first + length] - speed[first - 1]) > 1.5 / 3.6)
    ASSERT_LT(++first, index_at(500));
  fill_by_interpolation(speed, first, first + length, quantum);
  // standing (120-180 s), a current the heater's control keeps noisy, but for 20 s creeping by
  // rounding from 1.5 A to 1.8 A
  std::mt19937 rng(14);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double>& current = values(rec, "battery.i");
  for (std::size_t k = index_at(121); k < index_at(179); ++k) current[k] = quantized(1.5 + 1.2 * normal(rng), 0.1);
  current[index_at(140) - 1] = 1.5;
  current[index_at(160)] = 1.8;
  fill_by_interpolation(current, index_at(140), index_at(160), 0.1);
  const auto defects = find_defects(rec);
  expect_found(defects, "interpolated", "body.v", rec.time[first], rec.time[first + length - 1]);
  EXPECT_TRUE(of_kind(defects, "interpolated", "battery.i").empty()) << describe(defects);
}

// A column the map low-passes (the accelerometer) is compared filtered: a jolt of ten local sigmas
// is its vibration, a corrupted sample hundreds of sigmas out is a defect, and a filled stretch
// is found in the samples as written, before the filter would smooth it into its neighbours.
TEST(RecordingDefects, ALowPassedChannelIsCheckedAsWrittenAndFilteredWithoutItsDefects) {
  const lever::test::ScratchDirectory dir;
  const std::string log = dir.file("trip.csv"), map_path = dir.file("map.toml");
  {
    std::ofstream(map_path) << "[log]\ntime = \"t [s]\"\n[columns]\n\"body.v\" = { column = \"v [km/h]\" }\n"
                               "\"body.a_long\" = { column = \"a [m/s^2]\", lowpass = \"10 s\" }\n";
    std::ofstream out(log);
    out << "t [s],v [km/h],a [m/s^2]\n";
    std::mt19937 rng(15);
    std::normal_distribution<double> normal(0, 1);
    for (std::size_t k = 0; k * kStep <= 400; ++k) {
      const double t = double(k) * kStep, v = true_speed(t + 200);  // cruising at 90 +- 6 km/h
      double a = 0.02 * std::sin(t / 30) + 0.15 * normal(rng);
      if (k == index_at(100)) a += 1.5;  // a bump: ten sigmas for one sample
      if (k == index_at(200)) a += 40;   // a corrupted sample
      out << t << "," << quantized(v + 0.08 * normal(rng), 0.01) << "," << quantized(a, 0.01) << "\n";
    }
  }
  const lever::diagnose::LogMap map = lever::diagnose::read_log_map(map_path);
  Recording written = lever::diagnose::read_mapped_recording(log, map);
  fill_by_interpolation(values(written, "body.a_long"), index_at(300), index_at(320), 0.01);
  {
    std::ofstream out(log);  // the filled stretch written back, as the logger would have
    out << "t [s],v [km/h],a [m/s^2]\n";
    for (std::size_t k = 0; k < written.time.size(); ++k)
      out << written.time[k] << "," << values(written, "body.v")[k] * 3.6 << "," << values(written, "body.a_long")[k] << "\n";
  }
  written = lever::diagnose::read_mapped_recording(log, map);
  std::vector<RecordingDefect> defects;
  const Recording checked = lever::diagnose::read_checked_recording(log, &map, defects);
  EXPECT_EQ(defects.size(), 2u) << describe(defects);
  expect_found(defects, "spike", "body.a_long", 200.0, 200.0);
  expect_found(defects, "interpolated", "body.a_long", 300.0, 319.9);
  // filtered as if the defects' samples had never been written
  exclude_defects(written, defects);
  const std::vector<double> expected =
      lever::diagnose::zero_phase_lowpass(written.time, values(written, "body.a_long"), 10.0);
  const std::vector<double>& got = checked.find("body.a_long")->values;
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t k = 0; k < got.size(); ++k)
    if (!std::isnan(expected[k])) {
      EXPECT_NEAR(got[k], expected[k], 1e-12) << "at " << written.time[k];
    }
  EXPECT_TRUE(std::isnan(got[index_at(200)]));
  EXPECT_NEAR(got[index_at(200) + 1], got[index_at(200) - 1], 0.05);  // the 40 m/s^2 never reached it
}

TEST(RecordingDefects, ALogColumnFeedingTheDriveAndTheSpeedIsReportedOnceAndExcludedInBoth) {
  Recording rec = clean_trip(13);
  values(rec, "body.v")[index_at(450)] += 20 / 3.6;  // a spike in the log's one velocity column ...
  RecordingColumn drive = rec.columns[0];            // ... which the map feeds to the drive too
  drive.name = "cycle.v_target";
  rec.columns.insert(rec.columns.begin(), drive);
  const auto defects = find_defects(rec);
  ASSERT_EQ(defects.size(), 1u) << describe(defects);
  expect_found(defects, "spike", "body.v", 450.0, 450.0);
  exclude_defects(rec, defects);
  expect_missing(rec, "body.v", 450.0, 450.0);
  expect_missing(rec, "cycle.v_target", 450.0, 450.0);
  EXPECT_EQ(missing_count(rec), 2u);
}

TEST(RecordingDefects, DescribeNamesTheFileEveryDefectAndSaysNoneWhenClean) {
  EXPECT_EQ(describe_defects("a.csv", {}), "a.csv: no recording defect found\n");
  const std::vector<RecordingDefect> defects{
      {"battery.i", "stuck", 260.0, 289.9, 300, "constant at 12.3 A for 29.9 s"},
      {"", "gap", 299.9, 305.0, 0, "no sample for 5.1 s where the recording's step is 0.10 s"}};
  const std::string text = describe_defects("a.csv", defects);
  EXPECT_NE(text.find("a.csv: 2 recording defects excluded"), std::string::npos) << text;
  EXPECT_NE(text.find("  battery.i: stuck 260.0-289.9 s (300 samples): constant at 12.3 A for 29.9 s\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  time: gap 299.9-305.0 s: no sample for 5.1 s"), std::string::npos) << text;
}

// The set diagnose reads (fitting and held-out recordings alike) finds and excludes them on reading.
TEST(RecordingDefects, RecordingSetExcludesTheDefectsItFindsOnReading) {
  const lever::test::ScratchDirectory dir;
  const std::string path = dir.file("spiky.csv");
  {
    std::ofstream out(path);
    out << "time,cycle.v_target,body.v [km/h]\n";
    std::mt19937 rng(12);
    std::normal_distribution<double> noise(0, 0.08);
    for (std::size_t k = 0; k * kStep <= 120; ++k) {
      const double t = double(k) * kStep;
      const double v = true_speed(t + 20);  // starts moving at once
      double measured = v == 0 ? 0 : quantized(v + noise(rng), 0.01);
      if (k == index_at(60)) measured += 25;  // a spike at 60 s
      out << t << "," << v / 3.6 << "," << measured << "\n";
    }
  }
  const lever::diagnose::RecordingSet set(lever::test::source_path("models/volt_ev.toml"), {path});
  const auto& defects = set.defects(0);
  ASSERT_EQ(defects.size(), 1u) << describe(defects);
  expect_found(defects, "spike", "body.v", 60.0, 60.0);
  EXPECT_TRUE(std::isnan(set.recordings()[0].find("body.v")->values[index_at(60)]));
  EXPECT_FALSE(std::isnan(set.recordings()[0].find("cycle.v_target")->values[index_at(60)]));
}

}  // namespace
