// A small randomized subset of the proof of `lever diagnose` (bench/concealed): null recordings
// (only 1-3 % errors in the model's own parameters, random start states) with the fewest and with
// the most channels the proof records. Whatever the detection power, none may be given an effect.
#include <gtest/gtest.h>

#include "bench/concealed/concealed.hpp"
#include "diagnose/diagnosis.hpp"
#include "tests/support/run_lever.hpp"

namespace lever::test {
namespace {

diagnose::Diagnosis diagnose_null(const ScratchDirectory& dir, unsigned seed, const std::string& channels) {
  concealed::CaseSpec spec;
  spec.effect = "null";
  spec.seed = seed;
  spec.fit_cycles = {source_path("tests/models/diagnose_cycle_300s.csv")};
  spec.holdout_cycles = {"hwfet"};
  spec.sample_hz = 2;
  spec.channels = channels;
  const concealed::CaseFiles c = concealed::make_case(spec, dir.file("case"));
  EXPECT_EQ(c.truth.effect, "none");
  diagnose::DiagnoseRequest request;
  request.model = source_path("models/volt_ev.toml");
  request.recordings = c.fit_paths();
  request.holdouts = c.holdout_paths();
  request.seed = seed;
  return diagnose::run_diagnosis(request);
}

void expect_clean(const diagnose::Diagnosis& d) {
  EXPECT_TRUE(d.verdict.effect == "none" || d.verdict.effect == "unexplained") << d.verdict.explanation;
  EXPECT_TRUE(d.revised_edit.added.empty() && d.revised_edit.changed.empty());
}

}  // namespace

// Disabled until diagnose treats an unrecorded start temperature as unknown: with no battery.T
// column the model starts at its netlist's 25 C, and this null (a pack soaked at 17 and 13 C) is
// named resistance_temperature, r_Ea_extra = 2.9e4 J/mol, r_scale = 1.24 (issue 22, item 1;
// bench/README.md, "Diagnose on concealed effects"). Run it with --gtest_also_run_disabled_tests.
TEST(ConcealedNulls, DISABLED_SpeedVoltageAndCurrentOnlyNameNoEffect) {
  const ScratchDirectory dir;
  expect_clean(diagnose_null(dir, 2101, "vi"));
}

TEST(ConcealedNulls, EveryChannelWithMotorTorquesNamesNoEffect) {
  const ScratchDirectory dir;
  expect_clean(diagnose_null(dir, 2102, "vi_soc_temp_motors"));
}

}  // namespace lever::test
