// Locating the mismatch (issue 5, "Locate"): lever's own Volt output on a 300 s cycle that reaches
// 90 km/h, fed back, flags nothing; an offset on battery.i only above 50 km/h is found in those
// stretches and in the 50-80 and 80+ km/h bins; an offset everywhere is found everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "diagnose/mismatch_region.hpp"
#include "support/run_lever.hpp"
#include "support/volt_recording.hpp"

namespace {

using lever::diagnose::Mismatch;
using lever::test::ScratchDirectory;
using lever::test::source_path;

const double kOffset = 8.0;  // [A], about 5 % of the current's range on this cycle

// lever simulate on the 300 s cycle, written back as a recording; `edit` may change a row first.
std::string make_recording(const ScratchDirectory& dir, const std::string& name,
                           const std::function<void(lever::test::RecordingRow&)>& edit = {}) {
  return lever::test::make_volt_recording(dir, name, {"cycle.v_target", "body.v", "battery.v", "battery.i", "battery.T"},
                                          edit);
}

Mismatch locate(const std::string& recording) {
  return lever::diagnose::locate_mismatch(source_path("models/volt_ev.toml"), recording);
}

const lever::diagnose::RegionBin* bin(const Mismatch& m, const std::string& signal, const std::string& name) {
  for (const auto& b : m.regions)
    if (b.signal == signal && b.bin == name) return &b;
  return nullptr;
}

bool inside(const std::vector<lever::diagnose::TimeWindow>& windows, double t) {
  for (const auto& w : windows)
    if (t >= w.first && t <= w.second) return true;
  return false;
}

TEST(Mismatch, ItsOwnRecordingFlagsNothing) {
  const ScratchDirectory dir;
  const Mismatch m = locate(make_recording(dir, "self.csv"));
  ASSERT_EQ(m.signals.size(), 4u);
  EXPECT_TRUE(m.flagged.empty());
  EXPECT_TRUE(m.time_windows.empty());
  EXPECT_TRUE(m.evidence.empty());
  ASSERT_NE(bin(m, "battery.i", "80+ km/h"), nullptr);  // the cycle reaches every speed bin
  ASSERT_NE(bin(m, "battery.i", "charging"), nullptr);
  for (const auto& b : m.regions) {
    EXPECT_GT(b.samples, 0u);
    EXPECT_LT(std::abs(b.mean_normalised), 1e-3) << b.signal << " " << b.bin;  // the solver's tolerance
  }
}

TEST(Mismatch, OffsetAboveFiftyKmhIsFoundThereAndOnlyThere) {
  const ScratchDirectory dir;
  std::vector<double> fast_times, times;  // the analytic set: rows whose speed is above 50 km/h
  const auto offset_when_fast = [&](std::map<std::string, double>& r) {
    times.push_back(r["time"]);
    if (r["body.v"] * 3.6 <= 50.0) return;
    fast_times.push_back(r["time"]);
    r["battery.i"] += kOffset;
  };
  const Mismatch m = locate(make_recording(dir, "fast.csv", offset_when_fast));
  EXPECT_EQ(m.flagged, (std::vector<std::string>{"battery.i"}));
  ASSERT_FALSE(m.time_windows.empty());
  // At 1 Hz each row stands for one second: compare the flagged rows with the fast rows.
  std::size_t flagged = 0, flagged_fast = 0;
  for (double t : times) flagged += inside(m.time_windows, t);
  for (double t : fast_times) flagged_fast += inside(m.time_windows, t);
  ASSERT_GT(fast_times.size(), 100u);
  EXPECT_GE(double(flagged_fast), 0.8 * double(flagged));          // what is flagged is fast
  EXPECT_GE(double(flagged_fast), 0.8 * double(fast_times.size()));  // what is fast is flagged
  EXPECT_GE(m.time_windows.size(), 2u);  // two fast stretches, 53 s apart
  for (const char* fast : {"50-80 km/h", "80+ km/h"}) {
    const auto* b = bin(m, "battery.i", fast);
    ASSERT_NE(b, nullptr) << fast;
    EXPECT_NEAR(b->mean_residual, kOffset, 0.1 * kOffset) << fast;
  }
  for (const char* slow : {"0-20 km/h", "20-50 km/h"}) {
    const auto* b = bin(m, "battery.i", slow);
    ASSERT_NE(b, nullptr) << slow;
    EXPECT_LT(std::abs(b->mean_residual), 0.1 * kOffset) << slow;
  }
  ASSERT_EQ(m.evidence.size(), 1u);
  EXPECT_NE(m.evidence[0].find("battery.i: simulation below the measurement"), std::string::npos) << m.evidence[0];
}

TEST(Mismatch, OffsetEverywhereIsFoundEverywhere) {
  const ScratchDirectory dir;
  const Mismatch m = locate(make_recording(dir, "all.csv", [](std::map<std::string, double>& r) { r["battery.i"] -= kOffset; }));
  EXPECT_EQ(m.flagged, (std::vector<std::string>{"battery.i"}));
  ASSERT_EQ(m.time_windows.size(), 1u);
  EXPECT_LE(m.time_windows[0].first, 1.0);
  EXPECT_GE(m.time_windows[0].second, 299.0);
  EXPECT_NEAR(m.signals[2].flagged_mean * m.signals[2].scale, -kOffset, 0.01 * kOffset);  // battery.i, third column
  EXPECT_NE(m.evidence[0].find("simulation above the measurement"), std::string::npos) << m.evidence[0];
}

// Noise well above the 1 % floor sets the threshold itself and is not taken for a mismatch.
TEST(Mismatch, NoiseAloneIsNoMismatch) {
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<double> time, simulated, measured;
  for (int k = 0; k <= 600; ++k) {
    time.push_back(0.5 * k);
    simulated.push_back(50.0 * std::sin(0.02 * k));  // range about 100
    measured.push_back(simulated.back() + noise(random));
  }
  const auto s = lever::diagnose::locate_in_time("x", time, measured, simulated);
  EXPECT_NEAR(s.noise * s.scale, 3.0, 0.6);
  EXPECT_GT(s.threshold, 0.01);
  EXPECT_TRUE(s.windows.empty());
  for (double& m : measured) m += 12.0;  // and an offset of 4 sigma over it is found
  EXPECT_FALSE(lever::diagnose::locate_in_time("x", time, measured, simulated).windows.empty());
}

TEST(Mismatch, CommandLineWritesTheMismatch) {
  const ScratchDirectory dir;
  const std::string recording = make_recording(dir, "cli.csv", [](std::map<std::string, double>& r) { r["battery.i"] += kOffset; });
  const auto run = lever::test::run_lever(
      {"diagnose", source_path("models/volt_ev.toml"), "--recording", recording, "--report", dir.file("report")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("mismatch: battery.i: simulation below the measurement"), std::string::npos) << run.out;
  const std::string json = lever::test::read_file(dir.file("report/diagnosis.json"));
  for (const std::string& part : {std::string("\"baseline\""), std::string("\"mismatch\": {"), std::string("\"signals\": [\"battery.i\"]"),
                                  std::string("\"time_windows\": [["), std::string("\"regions\": [{\"bin\": \"0-20 km/h\""),
                                  std::string("\"component\": \"\""), "\"evidence\": \"" + recording + ": battery.i"})
    EXPECT_NE(json.find(part), std::string::npos) << part << " in\n" << json;
}

}  // namespace
