// The whole of `lever diagnose` on recordings the project generates with a concealed effect
// (bench/concealed): the effect named, its component and its parameter against the truth that
// made the recording, the held-out energy error cut; a null case (only 1-3 % parameter errors)
// with no effect named; the revised netlist running under `lever simulate`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "bench/concealed/concealed.hpp"
#include "diagnose/diagnosis.hpp"
#include "tests/support/summary_json.hpp"
#include "tests/support/run_lever.hpp"

namespace lever::test {
namespace {

concealed::CaseFiles make(const ScratchDirectory& dir, const std::string& effect, unsigned seed) {
  concealed::CaseSpec spec;
  spec.effect = effect;
  spec.seed = seed;
  spec.fit_cycles = {source_path("tests/models/diagnose_cycle_300s.csv")};
  spec.holdout_cycles = {"hwfet"};
  spec.sample_hz = 2;
  if (effect == "constant_load") spec.size = 800;  // [W] well above the detection limit (the draw starts at 30 W)
  return concealed::make_case(spec, dir.file("case"));
}

diagnose::Diagnosis diagnose_case(const concealed::CaseFiles& c) {
  diagnose::DiagnoseRequest request;
  request.model = source_path("models/volt_ev.toml");
  request.recordings = c.fit_paths();
  request.holdouts = c.holdout_paths();
  return diagnose::run_diagnosis(request);
}

const diagnose::FittedParameter* parameter(const diagnose::Verdict& v, const std::string& name) {
  for (const auto& p : v.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace

TEST(DiagnosePipeline, ConcealedConstantLoadIsNamedFittedAndConfirmedOnHeldOutData) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "constant_load", 2);
  ASSERT_EQ(c.truth.effect, "constant_load");
  const diagnose::Diagnosis d = diagnose_case(c);
  EXPECT_EQ(d.verdict.effect, "constant_load") << d.verdict.explanation;
  EXPECT_EQ(d.verdict.component, c.truth.component);
  const auto* P = parameter(d.verdict, "P");
  ASSERT_NE(P, nullptr);
  EXPECT_NEAR(P->value, c.truth.parameters.at("P"), 0.15 * c.truth.parameters.at("P"));
  EXPECT_GT(P->sigma, 0.0);
  ASSERT_TRUE(d.holdout_before.energy_error_pct && d.holdout_after.energy_error_pct);
  EXPECT_LT(std::abs(*d.holdout_after.energy_error_pct), 0.5 * std::abs(*d.holdout_before.energy_error_pct));
  EXPECT_LT(std::abs(*d.holdout_after.energy_error_pct), 2.0);
}

TEST(DiagnosePipeline, NullRecordingsNameNoEffect) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "null", 1001);
  ASSERT_EQ(c.truth.effect, "none");
  const diagnose::Diagnosis d = diagnose_case(c);
  EXPECT_TRUE(d.verdict.effect == "none" || d.verdict.effect == "unexplained") << d.verdict.explanation;
  EXPECT_TRUE(d.revised_edit.added.empty() && d.revised_edit.changed.empty());
}

TEST(DiagnosePipeline, CommandLineWritesTheDiagnosisAndARevisedModelThatRuns) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "constant_load", 2);
  std::vector<std::string> args{"diagnose", source_path("models/volt_ev.toml")};
  for (const std::string& r : c.fit_paths()) args.insert(args.end(), {"--recording", r});
  for (const std::string& h : c.holdout_paths()) args.insert(args.end(), {"--holdout", h});
  const std::string report = dir.file("report");
  args.insert(args.end(), {"--report", report, "--seed", "3"});
  const CliRun run = run_lever(args);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("verdict: constant_load"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("held out: battery-energy error"), std::string::npos);
  const std::string json = read_file(report + "/diagnosis.json");
  for (const char* key : {"\"baseline\"", "\"mismatch\"", "\"candidates\"", "\"verdict\"", "\"holdout\"", "\"before\"",
                          "\"after\"", "\"revised_model\"", "\"delta_bic\"", "\"holdout_gain_pct\"", "\"passed\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_TRUE(std::filesystem::exists(report + "/report.html"));
  const std::string revised = report + "/model_revised.toml";
  ASSERT_TRUE(std::filesystem::exists(revised));
  EXPECT_NE(read_file(revised).find("type = \"ConstantLoad\""), std::string::npos);
  // unchanged, from anywhere
  const CliRun sim = run_lever({"simulate", revised, "--cycle", source_path("tests/models/diagnose_cycle_60s.csv"), "-o",
                                dir.file("revised.csv"), "--signals", "fitted_load.P_elec"});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

// The battery-energy error `lever simulate --replay` prints ("error +1.234 %"), NaN when absent.
double replayed_error_pct(const std::string& out) {
  const std::size_t at = out.find("error ");
  return at == std::string::npos ? NAN : std::strtod(out.c_str() + at + 6, nullptr);
}

// The simulated energy it prints ("simulated 12.34 MJ") in joules.
double replayed_simulated_J(const std::string& out) {
  const std::size_t at = out.find("simulated ");
  return at == std::string::npos ? NAN : 1e6 * std::strtod(out.c_str() + at + 10, nullptr);
}

// Two recordings with the same file name in two folders: diagnosis.json keeps them apart (by
// path), records how each was driven and started, and `lever simulate model_revised.toml
// --replay` reproduces each one's after figure to 0.1 %, the held-out one's simulated energy
// near the truth's own (the truth netlist's simulation, not lever diagnose's).
TEST(DiagnosePipeline, TheRevisedModelReplaysEachRecordingsAfterFigure) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "constant_load", 2);
  ASSERT_EQ(c.fit_paths().size(), 1u);
  ASSERT_EQ(c.holdout_paths().size(), 1u);
  std::filesystem::create_directories(dir.file("a"));
  std::filesystem::create_directories(dir.file("b"));
  const std::string fitted = dir.file("a/trip.csv"), held = dir.file("b/trip.csv");
  std::filesystem::copy_file(c.fit_paths()[0], fitted);
  std::filesystem::copy_file(c.holdout_paths()[0], held);
  const std::string report = dir.file("report");
  const CliRun run = run_lever({"diagnose", source_path("models/volt_ev.toml"), "--recording", fitted, "--holdout", held,
                                "--report", report});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("verdict: constant_load"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("in-sample"), std::string::npos) << "before/after on the fitted recording too: " << run.out;
  const std::string json = read_file(report + "/diagnosis.json");
  const std::string revised = report + "/model_revised.toml";
  ASSERT_TRUE(std::filesystem::exists(revised));
  for (const std::string& path : {fitted, held}) {
    const std::string key = "\"" + path + "\": {\"full_path\": ";
    const std::size_t entry = json.find(key);
    ASSERT_NE(entry, std::string::npos) << path << " in " << json.substr(0, 2000);
    // the drives and starts diagnose used
    EXPECT_NE(json.find("\"driven\": [\"cycle.v_target\"", entry), std::string::npos);
    EXPECT_NE(json.find("\"started\": [", entry), std::string::npos);
    const double after = json_number(json.substr(entry), {"after", "energy_error_pct"});
    ASSERT_TRUE(std::isfinite(after)) << json.substr(entry, 1500);
    const CliRun replay = run_lever({"simulate", revised, "--replay", path});
    ASSERT_EQ(replay.exit_code, 0) << replay.err;
    EXPECT_NE(replay.out.find("driven by: cycle.v_target"), std::string::npos) << replay.out;
    EXPECT_NEAR(replayed_error_pct(replay.out), after, 0.1) << replay.out;
    // the load's energy on each, by path: two entries, not one "trip.csv"
    EXPECT_GT(json_number(json, {"energy_J", path}), 0.0) << path;
  }
  // held out: the revised model's energy is the truth's, which the model as written missed
  const CliRun replay = run_lever({"simulate", revised, "--replay", held});
  const concealed::RecordingInfo& truth = c.recordings[1];
  ASSERT_TRUE(truth.held_out);
  EXPECT_LT(std::abs(replayed_simulated_J(replay.out) - truth.energy_truth), 0.25 * std::abs(truth.energy_base - truth.energy_truth))
      << replay.out;
}

TEST(DiagnosePipeline, BadRecordingExitsWithTwoAndNamesTheFile) {
  const ScratchDirectory dir;
  const std::string bad = dir.file("bad.csv");
  {
    std::ofstream out(bad);
    out << "time,cycle.v_target,battery.i\n0,0,1\n2,0,1\n1,0,1\n";
  }
  const CliRun run = run_lever({"diagnose", source_path("models/volt_ev.toml"), "--recording", bad, "--holdout", bad});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("bad.csv"), std::string::npos) << run.err;
}

}  // namespace lever::test
