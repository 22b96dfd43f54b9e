// The generator of bench/concealed: its truths are what they claim (the concealed energy is the
// integral of the effect's own power law, worked out here from the law and the truth's
// parameters; the recorded channels are the drawn set; an out-of-library truth uses no template's
// component), sizes are drawn log-uniformly over the declared range, the proof's case list draws
// channel sets and fitted cycles, and the scoring never credits a template's name to physics
// outside the library.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "bench/concealed/concealed.hpp"
#include "bench/concealed/detection_curve.hpp"
#include "bench/concealed/effects.hpp"
#include "bench/concealed/harness.hpp"
#include "bench/concealed/simulate_truth.hpp"
#include "tests/support/run_lever.hpp"

namespace lever::test {
namespace {

concealed::CaseFiles make(const ScratchDirectory& dir, const std::string& kind, unsigned seed,
                          const std::string& channels = "vi_soc_temp") {
  concealed::CaseSpec spec;
  spec.effect = kind;
  spec.seed = seed;
  spec.fit_cycles = {source_path("tests/models/diagnose_cycle_300s.csv")};
  spec.sample_hz = 2;
  spec.channels = channels;
  return concealed::make_case(spec, dir.file("case"));
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// The recording's last time [s].
double last_time(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return std::stod(last.substr(0, last.find(',')));
}

// Time a clock-switched load is on within [0, end]: on over [phase + m*period, +duty*period).
double on_time(double period, double duty, double phase, double end) {
  double total = 0;
  for (double start = phase - period; start < end; start += period)
    total += std::max(0.0, std::min(end, start + duty * period) - std::max(0.0, start));
  return total;
}

}  // namespace

TEST(ConcealedGenerator, EachChannelSetRecordsExactlyItsColumns) {
  const std::vector<std::pair<std::string, std::string>> expected{
      {"vi", "time,cycle.v_target,body.v [km/h],battery.v [V],battery.i"},
      {"vi_soc", "time,cycle.v_target,body.v [km/h],battery.v [V],battery.i,battery.SOC"},
      {"vi_soc_temp", "time,cycle.v_target,body.v [km/h],battery.v [V],battery.i,battery.SOC,battery.T [C]"},
      {"vi_soc_temp_motors", "time,cycle.v_target,body.v [km/h],battery.v [V],battery.i,battery.SOC,battery.T [C],"
                             "mga.w [rpm],mgb.w [rpm],mga.tau [N*m],mgb.tau [N*m]"}};
  ASSERT_EQ(concealed::channel_set_names().size(), expected.size());
  for (const auto& [set, header] : expected) {
    const ScratchDirectory dir;
    const concealed::CaseFiles c = make(dir, "null", 7, set);
    EXPECT_EQ(c.channels, set);
    EXPECT_EQ(first_line(c.recordings.at(0).path), header) << set;
  }
}

TEST(ConcealedGenerator, RecordedMotorSpeedIsTheWheelSpeedThroughTheFixedRatio) {
  // In EV mode MGB turns at 7.392 times the axle (models/volt_ev.toml); the wheel's radius is 0.316 m.
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "null", 3, "vi_soc_temp_motors");
  std::ifstream in(c.recordings.at(0).path);
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string x; std::getline(cells, x, ',');) f.push_back(x);
    if (f.size() < 9 || f[2].empty() || f[8].empty()) continue;
    const double v = std::stod(f[2]) / 3.6;
    if (v < 10) continue;
    const double rpm = v / 0.316 * 7.392 * 60 / (2 * M_PI);
    EXPECT_NEAR(std::stod(f[8]), rpm, 0.02 * rpm + 60) << line;  // 60 rpm: 5 sigma of the two noises
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(ConcealedGenerator, ConstantLoadDrawsItsPowerForTheWholeRunAndMovesThePackEnergyByAsMuch) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "constant_load", 11);
  const double P = c.truth.parameters.at("P");
  EXPECT_DOUBLE_EQ(P, c.truth.size);
  const concealed::RecordingInfo& r = c.recordings.at(0);
  const double duration = last_time(r.path);
  // P_elec = P*v^2/(v^2 + 1 V^2): within 1e-5 of P at the pack's ~350 V.
  EXPECT_NEAR(r.energy_effect, P * duration, 2e-3 * P * duration);
  // The pack's terminal energy carries the load and nothing else changes (the motors draw their
  // power whatever the voltage): the same, to the trapezoid on the 2 Hz grid (1e-4 of the energy).
  EXPECT_NEAR(r.energy_moved, r.energy_effect, 2e-4 * r.energy_base);
}

TEST(ConcealedGenerator, DutyCycledLoadIsAnEquationComponentWhoseEnergyIsItsOnTimeTimesItsPower) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "duty_cycled_load", 5);
  const concealed::Truth& t = c.truth;
  EXPECT_FALSE(t.in_library);
  const auto& templates = concealed::template_names();
  EXPECT_EQ(std::find(templates.begin(), templates.end(), t.effect), templates.end());
  const std::string truth = read_file(c.truth_netlist);
  for (const char* candidate : {"ConstantLoad", "ThermostaticLoad", "DragTorque", "SensorOffset", "Grade"})
    EXPECT_EQ(truth.find(candidate), std::string::npos) << candidate;
  EXPECT_NE(truth.find("TruthDutyCycledLoad"), std::string::npos);

  const concealed::RecordingInfo& r = c.recordings.at(0);
  const double on = on_time(t.parameters.at("period"), t.parameters.at("duty"), t.parameters.at("phase"), last_time(r.path));
  ASSERT_GT(on, 0);
  EXPECT_NEAR(r.energy_effect, t.parameters.at("P_on") * on, 2e-3 * t.parameters.at("P_on") * on);
  EXPECT_NEAR(r.energy_moved, r.energy_effect, 2e-4 * r.energy_base);
}

TEST(ConcealedGenerator, CubicDragDissipatesTheIntegralOfKTimesSpeedToTheFourth) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "cubic_drag", 9);
  const concealed::Truth& t = c.truth;
  EXPECT_FALSE(t.in_library);
  EXPECT_EQ(t.component, "mgb");
  EXPECT_NEAR(t.parameters.at("k") * std::pow(400.0, 3), t.size, 1e-9 * t.size);  // size: torque at 400 rad/s
  const std::string truth = read_file(c.truth_netlist);
  EXPECT_EQ(truth.find("DragTorque"), std::string::npos);

  // k*w^4 over the truth's own shaft speed, on a 10 Hz grid of the same run.
  const concealed::RecordingInfo& r = c.recordings.at(0);
  const std::string fine = dir.file("fine.toml");
  std::ofstream(fine) << "[model]\nbase = \"" << r.netlist << "\"\n[settings]\ninterval = 0.1\n";
  const Results run = concealed::simulate_on_cycle(fine, source_path("tests/models/diagnose_cycle_300s.csv"), {"mgb.w"});
  const std::vector<double> w = concealed::column(run, "mgb.w");
  std::vector<double> power(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) power[k] = t.parameters.at("k") * std::pow(w[k], 4);
  const double expected = concealed::integral(run.time, power);
  ASSERT_GT(expected, 0);
  EXPECT_NEAR(r.energy_effect, expected, 3e-3 * expected);
}

TEST(ConcealedGenerator, OnlyTheCaseRunnerReadsDiagnoseTheGeneratorDoesNot) {
  // The truths must not be built with diagnose's candidate code: a shared error would cancel.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("bench/concealed"))) {
    const std::string name = entry.path().filename().string();
    if (name == "run_case.cpp" || (entry.path().extension() != ".cpp" && entry.path().extension() != ".hpp")) continue;
    ++files;
    EXPECT_EQ(read_file(entry.path().string()).find("#include \"diagnose/"), std::string::npos) << name;
  }
  EXPECT_GT(files, 10);
}

TEST(ConcealedGenerator, SizesAreLogUniformOverTheDeclaredRange) {
  for (const std::string& kind : concealed::kind_names()) {
    const concealed::SizeRange& range = concealed::size_range(kind);
    ASSERT_LT(range.lo, range.hi) << kind;
    std::mt19937 rng(42);
    const int n = 1000;
    int below_geometric_mean = 0, below_lowest_tenth = 0;
    const double tenth = range.lo * std::pow(range.hi / range.lo, 0.1);
    for (int k = 0; k < n; ++k) {
      const concealed::Effect e = concealed::draw_effect(kind, rng);
      ASSERT_GE(e.truth.size, range.lo) << kind;
      ASSERT_LE(e.truth.size, range.hi) << kind;
      below_geometric_mean += e.truth.size < std::sqrt(range.lo * range.hi);
      below_lowest_tenth += e.truth.size < tenth;
    }
    // Binomial(1000, 0.5) and (1000, 0.1): 5 sigma is 0.079 and 0.047.
    EXPECT_NEAR(below_geometric_mean / double(n), 0.5, 0.08) << kind;
    EXPECT_NEAR(below_lowest_tenth / double(n), 0.1, 0.047) << kind;
  }
}

TEST(ConcealedGenerator, ProofCaseListDrawsChannelSetsAndFittedCyclesAndIsFixedBySeed) {
  concealed::ProofOptions options;
  options.effects = 60;
  options.nulls = 10;
  options.out = "/tmp/unused";
  options.seed = 123;
  const auto cases = concealed::proof_cases(options);
  ASSERT_EQ(cases.size(), 70u);
  std::set<std::string> sets, kinds;
  std::set<std::size_t> fitted_counts;
  for (const auto& c : cases) {
    sets.insert(c.spec.channels);
    if (c.spec.effect != "null") kinds.insert(c.spec.effect);
    fitted_counts.insert(c.spec.fit_cycles.size());
    ASSERT_FALSE(c.spec.holdout_cycles.empty());
    std::vector<std::string> all = c.spec.fit_cycles;
    all.insert(all.end(), c.spec.holdout_cycles.begin(), c.spec.holdout_cycles.end());
    std::sort(all.begin(), all.end());
    EXPECT_EQ(all, (std::vector<std::string>{"hwfet", "udds", "us06"}));
  }
  EXPECT_EQ(sets.size(), concealed::channel_set_names().size());
  EXPECT_EQ(kinds.size(), concealed::kind_names().size());
  EXPECT_EQ(fitted_counts, (std::set<std::size_t>{1, 2}));

  const auto again = concealed::proof_cases(options);
  options.seed = 124;
  const auto other = concealed::proof_cases(options);
  int same = 0, differ = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    same += again[k].spec.seed == cases[k].spec.seed && again[k].spec.channels == cases[k].spec.channels;
    differ += other[k].spec.seed != cases[k].spec.seed;
  }
  EXPECT_EQ(same, 70);
  EXPECT_EQ(differ, 70);
}

TEST(ConcealedGenerator, ScoringNeverCreditsATemplateNameForPhysicsOutsideTheLibrary) {
  concealed::CaseFiles c;
  c.truth.kind = "cubic_drag";
  c.truth.effect = "cubic_drag";
  c.truth.component = "mgb";
  c.truth.in_library = false;
  c.truth.parameters["k"] = 1e-8;
  concealed::CaseResult r;
  r.effect = "drag_torque";
  r.component = "mgb";
  concealed::Score s = concealed::score(c, r);
  EXPECT_TRUE(s.template_name);
  EXPECT_FALSE(s.named);
  r.effect = "unexplained";
  s = concealed::score(c, r);
  EXPECT_FALSE(s.template_name);
  EXPECT_FALSE(s.named);
  EXPECT_TRUE(s.detected);
  r.effect = "discovered_drag";  // a form no template has, at the right place
  r.parameters["k"] = 1.1e-8;
  s = concealed::score(c, r);
  EXPECT_TRUE(s.named);
  EXPECT_TRUE(s.parameters);

  concealed::CaseFiles null_case;
  null_case.truth.kind = "null";
  null_case.truth.effect = "none";
  r = {};
  r.effect = "constant_load";
  EXPECT_TRUE(concealed::score(null_case, r).false_positive);
  r.effect = "none";
  EXPECT_FALSE(concealed::score(null_case, r).false_positive);

  // A library effect within the verdict's set is named, not top-1, and its parameters not compared.
  concealed::CaseFiles road;
  road.truth.kind = road.truth.effect = "road_load_error";
  road.truth.component = "body";
  road.truth.parameters["F0"] = 150;
  r = {};
  r.effect = "grade";
  r.component = "body";
  r.indistinguishable = {"road_load_error@body"};
  s = concealed::score(road, r);
  EXPECT_TRUE(s.named);
  EXPECT_FALSE(s.top1);
  EXPECT_FALSE(s.parameters);
}

TEST(ConcealedGenerator, DetectionCurveIsTheWeakestSizeNamedInNinetyPercentAtOrAbove) {
  std::vector<concealed::CurveCase> cases;
  for (int k = 1; k <= 20; ++k) cases.push_back({double(k), k >= 8, double(k), 0.1 * k});
  cases[14].named = false;  // one miss at 15: 12 of the 13 from 8 up named (92 %)
  const concealed::DetectionCurve d = concealed::detection_curve(cases, true);
  ASSERT_TRUE(d.threshold);
  EXPECT_EQ(*d.threshold, 8);
  EXPECT_EQ(d.at_or_above, 13);
  EXPECT_EQ(d.named, 12);
  EXPECT_NEAR(*d.energy_after, 2.0, 1e-12);
  // A cap: the smaller the stronger.
  for (auto& c : cases) c.named = c.size <= 5;
  const concealed::DetectionCurve cap = concealed::detection_curve(cases, false);
  ASSERT_TRUE(cap.threshold);
  EXPECT_EQ(*cap.threshold, 5);
  // The strongest case missed: not reached.
  cases.assign({{3, false, 1, {}}, {2, true, 1, {}}});
  EXPECT_FALSE(concealed::detection_curve(cases, true).threshold);
}

}  // namespace lever::test
