// Whether a recording's battery energy is explained (diagnose/energy_check.hpp): a pack whose
// measured current runs 5 % above the model's is 5 % off, beyond what its noise allows; the same
// pack measured with white noise alone is within it. And the words a verdict is given in: no
// "+- nan", no "0 +- 0", no "-2117.9 %".
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "diagnose/energy_check.hpp"
#include "diagnose/gates.hpp"
#include "diagnose/verdict_words.hpp"

namespace lever::diagnose {
namespace {

constexpr double kSigmaV = 0.5, kSigmaI = 0.3;

// 600 s at 10 Hz of a pack at 380 V drawing a current that swings 10-50 A; the measurement is
// the simulation's current times `current_scale`, plus white noise.
SimulatedRecording pack_run(double current_scale, unsigned seed) {
  SimulatedRecording run;
  run.path = "trip.csv";
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  RecordingColumn v, i;
  v.name = "battery.v", i.name = "battery.i";
  std::vector<double> sv, si;
  for (int k = 0; k <= 6000; ++k) {
    const double t = 0.1 * k;
    const double current = 30.0 + 20.0 * std::sin(2 * M_PI * t / 60.0);
    run.recording.time.push_back(t);
    sv.push_back(380.0 - 0.1 * current);
    si.push_back(current);
    v.values.push_back(sv.back() + kSigmaV * noise(random));
    i.values.push_back(current * current_scale + kSigmaI * noise(random));
  }
  run.recording.columns = {v, i};
  run.measured = {"battery.v", "battery.i"};
  run.simulated = {sv, si};
  return run;
}

std::vector<EnergyCheck> check(const SimulatedRecording& run) {
  const ChannelSigma sigma{{"battery.v", kSigmaV}, {"battery.i", kSigmaI}};
  const Residuals r = weighted_residuals({run}, sigma);
  return energy_checks({run}, r, r, sigma);
}

}  // namespace

TEST(EnergyCheck, ACurrentFivePercentHighIsBeyondItsNoise) {
  const std::vector<EnergyCheck> c = check(pack_run(1.05, 1));
  ASSERT_EQ(c.size(), 1u);
  ASSERT_TRUE(c[0].calibrated_pct);
  EXPECT_NEAR(*c[0].calibrated_pct, 5.0, 0.1);  // v*i with i 5 % high: 5 % more energy
  EXPECT_TRUE(c[0].beyond());
  const std::string words = energy_beyond_noise(c);
  EXPECT_NE(words.find("trip.csv's battery energy is off by +5.0"), std::string::npos) << words;
  const std::string verdict = verdict_without_effect(false, {}, words);
  EXPECT_EQ(verdict.find("within their noise"), std::string::npos) << verdict;
  EXPECT_NE(verdict.find("off by"), std::string::npos) << verdict;
}

TEST(EnergyCheck, WhiteNoiseAloneIsWithinIt) {
  const std::vector<EnergyCheck> c = check(pack_run(1.0, 2));
  ASSERT_TRUE(c[0].calibrated_pct);
  EXPECT_LT(std::abs(*c[0].calibrated_pct), 0.1);
  EXPECT_FALSE(c[0].beyond()) << c[0].allowed_pct;
  EXPECT_EQ(energy_beyond_noise(c), "");
  EXPECT_NE(verdict_without_effect(false, {}, "").find("within their noise"), std::string::npos);
}

TEST(VerdictWords, AnUncertaintyIsShownOnlyWhereThereIsOne) {
  EXPECT_EQ(parameter_words({"P", "W", 248.3, 12.0, true}), "P = 248.3 +- 12 W");
  EXPECT_EQ(parameter_words({"P", "W", 248.3, NAN, true}), "P = 248.3 W (uncertainty unresolved)");
  EXPECT_EQ(parameter_words({"c0", "N*m", 0.0, 0.0, true}), "c0 = 0 N*m (uncertainty unresolved)");
  EXPECT_EQ(parameter_words({"c2", "", 0.0, 0.0, false}), "c2 = 0 (not fitted)");
}

TEST(VerdictWords, AResidualGrownTwentyfoldReadsAsAFactor) {
  EXPECT_EQ(residual_change_words(12.34), "falls by 12.3 %");
  EXPECT_EQ(residual_change_words(-40.0), "grows by 40.0 %");
  EXPECT_EQ(residual_change_words(-2117.9), "grows 22.2-fold");
  EXPECT_EQ(gain_cell(-2117.9), "x22.2");
  EXPECT_EQ(gain_cell(12.34), "12.3");
}

TEST(VerdictWords, TheWinnerIsSetAgainstItsRunnersUp) {
  CandidateResult winner{"constant_load", "battery"}, same{"constant_load", "battery"}, offset{"sensor_offset", "battery"},
      drag{"drag_torque", "mgb"};
  winner.passed = offset.passed = true;
  winner.delta_bic_calibrated = -80.0, offset.delta_bic_calibrated = -75.0;
  winner.holdout_gain_pct = 40.0, offset.holdout_gain_pct = 12.0;
  offset.channel = "battery.i";
  drag.reason = "delta BIC -3.0 against the calibrated model, above -10: not enough evidence";
  const std::string why = why_it_won({winner, same, offset, drag});
  EXPECT_NE(why.find("constant_load (battery) over sensor_offset (battery.i) passed too, with delta BIC -75.0 against the "
                     "winner's -80.0; held out its residual falls by 12.0 % against the winner's falls by 40.0 %"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("drag_torque (mgb) failed: delta BIC -3.0"), std::string::npos) << why;
}

}  // namespace lever::diagnose
