// lever diagnose's power on concealed effects the recordings carry less evidence of
// (bench/concealed truth netlists, simulated): a constant load in recordings without a SOC
// channel, whose start the voltage alone says. The truth's own
// parameters are the reference, never lever's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "bench/concealed/concealed.hpp"
#include "diagnose/diagnosis.hpp"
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
  return concealed::make_case(spec, dir.file("case"));
}

// The recording rewritten without the column named `name` (its header cell and every row's cell).
void drop_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line, out;
  int drop = -1;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (header)
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k].rfind(name, 0) == 0) drop = static_cast<int>(k);
    header = false;
    std::string kept;
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != drop) kept += (kept.empty() ? "" : ",") + cells[k];
    out += kept + "\n";
  }
  ASSERT_GE(drop, 0) << name << " in " << path;
  in.close();
  std::ofstream(path) << out;
}

diagnose::Diagnosis diagnose_case(const concealed::CaseFiles& c) {
  diagnose::DiagnoseRequest request;
  request.model = source_path("models/volt_ev.toml");
  request.recordings = c.fit_paths();
  request.holdouts = c.holdout_paths();
  return diagnose::run_diagnosis(request);
}

}  // namespace

// Without battery.SOC the start is inferred from the voltage, where the load's own current
// already pulls it down; fixed there before the load was fitted, the start absorbed the load: on
// this case the load was fitted at 725 W against the truth's 1123 W (-35 %). Free in the fit,
// the start leaves the load its size. (The verdict here is a current sensor's offset, which
// without a SOC channel explains the current as well: not what this test is about.)
TEST(DiagnosePower, AConstantLoadIsSizedWithoutASocChannel) {
  const ScratchDirectory dir;
  const concealed::CaseFiles c = make(dir, "constant_load", 2);
  for (const std::string& p : c.fit_paths()) drop_column(p, "battery.SOC");
  for (const std::string& p : c.holdout_paths()) drop_column(p, "battery.SOC");
  const diagnose::Diagnosis d = diagnose_case(c);
  const auto load = std::find_if(d.candidates.begin(), d.candidates.end(),
                                 [](const diagnose::CandidateResult& r) { return r.effect == "constant_load"; });
  ASSERT_NE(load, d.candidates.end());
  EXPECT_TRUE(load->passed) << load->reason;
  const double truth = c.truth.parameters.at("P");
  ASSERT_EQ(load->parameters.front().name, "P");
  EXPECT_NEAR(load->parameters.front().value, truth, 0.15 * truth) << d.verdict.explanation;
  bool inferred = false;
  for (const diagnose::RecordingFigures& r : d.recordings) inferred = inferred || !r.before.inferred.empty();
  EXPECT_TRUE(inferred) << "the start came from the voltage";
}

}  // namespace lever::test
