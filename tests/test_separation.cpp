// What tells apart two effects the recordings fit alike (diagnose/separation.hpp): built runs
// where a drag on a shaft and a road-load term give the same pack current within a hair, the
// same on a second recording, but put a different torque on the shaft, which no recording
// measures. The separating measurement is that torque, the closest recorded one the current on
// the recording where the two differ at all.
#include <gtest/gtest.h>

#include <cmath>

#include "diagnose/separation.hpp"

namespace lever::diagnose {
namespace {

SimulatedRecording run(const std::string& path, double current_shift, double shaft_torque) {
  SimulatedRecording r;
  r.path = path;
  std::vector<double> i, tau;
  for (int k = 0; k < 100; ++k) {
    r.recording.time.push_back(k);
    i.push_back(20.0 + 5.0 * std::sin(0.1 * k) + current_shift);
    tau.push_back(shaft_torque * (1.0 + 0.5 * std::sin(0.1 * k)));
  }
  r.recording.columns = {{"battery.i", "", {}, 1, i}};
  r.measured = {"battery.i"};
  r.simulated = {i};
  r.context["mgb.tau"] = tau;
  return r;
}

}  // namespace

TEST(Separation, TheUnrecordedShaftTorqueSeparatesADragFromARoadLoad) {
  const std::vector<SimulatedRecording> drag{run("udds.csv", 0.0, 30.0), run("us06.csv", 0.0, 60.0)};
  const std::vector<SimulatedRecording> road{run("udds.csv", 0.01, 20.0), run("us06.csv", 0.04, 45.0)};
  const ChannelSigma sigma{{"battery.i", 0.5}};
  const Separation s = separate({"drag_torque@mgb", &drag}, {"road_load_error@body", &road}, sigma);
  EXPECT_EQ(s.channel, "battery.i");
  EXPECT_EQ(s.recording, "us06.csv");
  EXPECT_NEAR(s.recorded_sigmas, 0.04 / 0.5, 1e-9);
  EXPECT_EQ(s.unrecorded, "mgb.tau");
  EXPECT_NEAR(s.unrecorded_share, 1.0 / 3.0, 1e-9);  // 10 of 30 N*m on the first recording
  const std::string words = separation_words("drag_torque@mgb", "road_load_error@body", s);
  EXPECT_NE(words.find("a recording of mgb.tau"), std::string::npos) << words;
  EXPECT_NE(words.find("battery.i on us06.csv"), std::string::npos) << words;
}

TEST(Separation, ASensorOffsetIsComparedThroughItsOffset) {
  // an offset of 1 A on the current against a load drawing 1 A more: the same reading
  const std::vector<SimulatedRecording> base{run("udds.csv", 0.0, 30.0)}, load{run("udds.csv", 1.0, 30.0)};
  const Separation s = separate({"sensor_offset@battery.i", &base, "battery.i", 1.0}, {"constant_load@battery", &load},
                                {{"battery.i", 0.5}});
  EXPECT_NEAR(s.recorded_sigmas, 0.0, 1e-9);
  EXPECT_EQ(s.unrecorded, "");
}

}  // namespace lever::diagnose
