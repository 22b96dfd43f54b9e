// The numerical parts of lever diagnose's fits against answers known in closed form: bounded
// least squares, the effective sample size of an AR(1) series, the thermostat's thresholds read
// off a residual power, and the SOC start read off a voltage.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "diagnose/box_least_squares.hpp"
#include "diagnose/evidence.hpp"
#include "diagnose/recording.hpp"
#include "diagnose/start_from_voltage.hpp"
#include "diagnose/switching_thresholds.hpp"
#include "tests/support/run_lever.hpp"

namespace lever::test {
namespace {

using lever::diagnose::box_least_squares;

}  // namespace

TEST(BoxLeastSquares, UnboundedIsTheNormalEquationsSolution) {
  // r + J x = 0 solved exactly by x = (1, -2) for these columns
  const std::vector<double> c1{1, 0, 1, 2}, c2{0, 1, 1, -1};
  std::vector<double> r(4);
  for (int i = 0; i < 4; ++i) r[i] = -(1.0 * c1[i] - 2.0 * c2[i]);
  const auto s = box_least_squares(r, {&c1, &c2}, {-10, -10}, {10, 10});
  EXPECT_NEAR(s.x[0], 1.0, 1e-10);
  EXPECT_NEAR(s.x[1], -2.0, 1e-10);
  EXPECT_NEAR(s.cost, 0.0, 1e-18);
}

TEST(BoxLeastSquares, ABoundHoldsAndTheOtherVariableAdaptsToIt) {
  // orthogonal columns: each variable is its own 1-D problem; x1 wants -2 but may not go below -1
  const std::vector<double> c1{1, 0, 0}, c2{0, 1, 0};
  const std::vector<double> r{-1, 2, 3};
  const auto s = box_least_squares(r, {&c1, &c2}, {-5, -1}, {5, 5});
  EXPECT_NEAR(s.x[0], 1.0, 1e-9);
  EXPECT_NEAR(s.x[1], -1.0, 1e-12);  // on its bound exactly
  EXPECT_NEAR(s.cost, 0 + 1 + 9, 1e-9);  // (2 - 1)^2 left on the second row, 3^2 untouched
}

TEST(BoxLeastSquares, NearlyCollinearColumnsReachTheExactOptimum) {
  // columns 1e-3 apart (a condition number of ~1e6 in the normal equations): coordinate descent
  // would need about a million sweeps; the answer is x = (3, -1)
  std::vector<double> c1(50), c2(50), r(50);
  for (int i = 0; i < 50; ++i) {
    c1[i] = std::sin(0.1 * i);
    c2[i] = c1[i] + 1e-3 * std::cos(0.3 * i);
    r[i] = -(3 * c1[i] - 1 * c2[i]);
  }
  const auto s = box_least_squares(r, {&c1, &c2}, {-100, -100}, {100, 100});
  EXPECT_NEAR(s.x[0], 3.0, 1e-4);  // the 1e-12 ridge against a 1e-6 eigenvalue
  EXPECT_NEAR(s.x[1], -1.0, 1e-4);
}

TEST(Evidence, EffectiveSamplesOfWhiteNoiseAreAllOfThem) {
  std::mt19937 random(1);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(20000);
  for (double& v : x) v = noise(random);
  EXPECT_NEAR(lever::diagnose::effective_samples(x), 20000, 20000 * 0.1);
}

TEST(Evidence, EffectiveSamplesOfAnAr1SeriesFollowItsCorrelationTime) {
  // AR(1) with rho = 0.99: integrated autocorrelation time (1 + rho)/(1 - rho) = 199
  std::mt19937 random(2);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(200000);
  double v = 0.0;
  for (double& s : x) s = v = 0.99 * v + noise(random);
  const double n_eff = lever::diagnose::effective_samples(x);
  EXPECT_NEAR(n_eff, 200000.0 / 199.0, 0.3 * 200000.0 / 199.0);
}

namespace {

// The pack's voltage (white noise, or a slow wander) beside the torque (white noise and a slow
// misfit) before an effect; after it, the torque's misfit is gone and the voltage has moved by a
// scatter of 0.1 % of the whole.
void shaft_residuals(bool slow_voltage, lever::diagnose::Residuals& before, lever::diagnose::Residuals& after) {
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0, 1);
  const int n = 4000;
  before.channels = after.channels = {"battery.v", "motor.tau"};
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < n; ++k) {
      const double white = noise(random), misfit = c == 1 ? 2.0 * std::sin(2 * M_PI * k / 400.0) : 0.0;
      const double voltage = slow_voltage ? 3.0 * std::sin(2 * M_PI * k / 2000.0) + 0.1 * white : white;
      before.r.push_back(c == 0 ? voltage : white + misfit);
      after.r.push_back(c == 0 ? voltage * std::sqrt(1.001) : white);
      for (auto* r : {&before, &after}) r->channel.push_back(c), r->recording.push_back(0);
    }
}

}  // namespace

TEST(Evidence, AtARecordedShaftTheEvidenceIsCountedOverTheChannelsTheEffectMoves) {
  // Over the moved channel the BIC is that channel's own, N ln(RSS'/RSS) + ln N with N its
  // effective samples, whatever the channel beside it; pooled, the channel the effect cannot
  // change sets N (the median of the two) and so the evidence.
  std::vector<double> own, pooled;
  for (bool slow : {false, true}) {
    lever::diagnose::Residuals before, after;
    shaft_residuals(slow, before, after);
    EXPECT_EQ(lever::diagnose::moved_channels(before, after), std::vector<std::string>{"motor.tau"});
    const auto torque = [](const lever::diagnose::Residuals& r) {
      return std::vector<double>(r.r.begin() + r.r.size() / 2, r.r.end());
    };
    double rss_before = 0, rss_after = 0;
    for (double x : torque(before)) rss_before += x * x;
    for (double x : torque(after)) rss_after += x * x;
    const double samples = lever::diagnose::effective_samples(torque(before));
    own.push_back(lever::diagnose::delta_bic(before, after, 1, true));
    pooled.push_back(lever::diagnose::delta_bic(before, after, 1));
    EXPECT_NEAR(own.back(), samples * std::log(rss_after / rss_before) + std::log(samples), 1e-9 * std::abs(own.back()));
  }
  EXPECT_DOUBLE_EQ(own[0], own[1]);
  EXPECT_GT(std::abs(pooled[0] - pooled[1]), 10.0);
}

TEST(Evidence, AnEffectSeenInSeveralChannelsIsJudgedOnEachChannelsOwnSamples) {
  // A load moves the white current (its misfit gone) and the slow SOC (halved); a sensor offset
  // the current alone, by as much. Each channel counts its own effective samples, so the load's
  // evidence is the offset's plus the SOC's: never weaker for being seen in more channels.
  std::mt19937 random(4);
  std::normal_distribution<double> noise(0, 1);
  const int n = 4000;
  lever::diagnose::Residuals before, load, offset;
  for (auto* r : {&before, &load, &offset}) r->channels = {"battery.i", "battery.SOC", "motor.tau"};
  std::vector<std::vector<double>> channel_before(3), channel_load(3);
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < n; ++k) {
      const double white = noise(random), slow = 4.0 * std::sin(2 * M_PI * k / 2500.0) + 0.2 * white;
      const double b = c == 0 ? white + 0.5 : c == 1 ? slow : white;
      const double l = c == 0 ? white : c == 1 ? 0.5 * slow : b;
      before.r.push_back(b), load.r.push_back(l), offset.r.push_back(c == 0 ? white : b);
      channel_before[c].push_back(b), channel_load[c].push_back(l);
      for (auto* r : {&before, &load, &offset}) r->channel.push_back(c), r->recording.push_back(0);
    }
  EXPECT_EQ(lever::diagnose::moved_channels(before, load), (std::vector<std::string>{"battery.i", "battery.SOC"}));
  const auto rss = [](const std::vector<double>& x) {
    double s = 0;
    for (double v : x) s += v * v;
    return s;
  };
  double expected = 0, samples = 0;
  for (int c = 0; c < 2; ++c) {
    const double n_c = lever::diagnose::effective_samples(channel_before[c]);
    expected += n_c * std::log(rss(channel_load[c]) / rss(channel_before[c]));
    samples += n_c;
  }
  expected += std::log(samples);
  const double with_load = lever::diagnose::delta_bic(before, load, 1, true);
  EXPECT_NEAR(with_load, expected, 1e-9 * std::abs(expected));
  EXPECT_LT(lever::diagnose::effective_samples(channel_before[1]), 0.05 * n);  // the SOC is slow
  EXPECT_LT(with_load, lever::diagnose::delta_bic(before, offset, 1, true));
}

TEST(SwitchingThresholds, HysteresisLoadIsReadOffTheResidualPower) {
  // the pack warms from 28 to 36 C and cools back; a 2 kW load is on above 33 C until below 31 C
  lever::diagnose::SimulatedRecording run;
  const double T_on = 273.15 + 33, T_off = 273.15 + 31, P = 2000;
  std::vector<double> T, v, i, vs, is, t;
  for (int k = 0; k <= 2000; ++k) {
    t.push_back(k);
    T.push_back(273.15 + 32 - 4 * std::cos(2 * M_PI * k / 1000.0));
  }
  const std::vector<double> on = lever::diagnose::hysteresis(T, T_on, T_off);
  for (int k = 0; k <= 2000; ++k) {
    vs.push_back(380.0), is.push_back(10.0 + 5 * std::sin(0.01 * k));
    v.push_back(380.0), i.push_back(is.back() + on[k] * P / 380.0);
  }
  run.recording.time = t;
  run.recording.columns = {{"battery.v", "", {}, 1, v}, {"battery.i", "", {}, 2, i}, {"battery.T", "", {}, 3, T}};
  run.measured = {"battery.v", "battery.i", "battery.T"};
  run.simulated = {vs, is, T};
  const auto fit = lever::diagnose::switching_thresholds({run}, "battery");
  ASSERT_TRUE(fit.found);
  EXPECT_NEAR(fit.T_on, T_on, 0.25);
  EXPECT_NEAR(fit.T_off, T_off, 0.25);
  EXPECT_NEAR(fit.power, P, 0.02 * P);
}

TEST(StartFromVoltage, AnUnmeasuredSocStartIsFoundFromThePackVoltage) {
  const ScratchDirectory dir;
  const std::string raw = dir.file("raw.csv");
  const auto run = run_lever({"simulate", source_path("models/volt_ev.toml"), "--cycle",
                              source_path("tests/models/diagnose_cycle_60s.csv"), "--rtol", "1e-5", "--set",
                              "battery.SOC_start=0.62", "--signals", "cycle.v_target,battery.v,battery.i", "-o", raw});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // drop the repeated event rows: a recording's time increases
  std::ifstream in(raw);
  std::ofstream out(dir.file("rec.csv"));
  std::string line, last;
  while (std::getline(in, line)) {
    const std::string time = line.substr(0, line.find(','));
    if (time != last) out << line << "\n";
    last = time;
  }
  out.close();
  const auto starts = lever::diagnose::soc_start_from_voltage(source_path("models/volt_ev.toml"),
                                                               lever::diagnose::read_recording(dir.file("rec.csv")));
  ASSERT_EQ(starts.size(), 1u);
  EXPECT_EQ(starts[0].instance, "battery");
  EXPECT_NEAR(starts[0].value, 0.62, 0.005);  // the netlist says 0.9
}

}  // namespace lever::test
