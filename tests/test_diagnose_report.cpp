// lever diagnose's report.html from a Diagnosis built by hand: self-contained, one shaded band per
// flagged window and signal, every candidate and held-out figure shown, the region map's cells the
// mean residual as % of range, NaN samples gaps (null in the chart data, never "NaN" text), and
// long recordings kept whole in the charts' data (the page thins only what it draws). What the
// charts do in a browser: tests/browser/charts.test.mjs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include "apps/lever/diagnose_report.hpp"
#include "support/chart_page.hpp"

namespace lever {
namespace {

using diagnose::Diagnosis;
using diagnose::RecordingTraces;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The <tr ...> element that starts with `start`, up to its </tr>.
std::string row_of(const std::string& html, const std::string& start) {
  const std::size_t at = html.find(start);
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</tr>", at) - at);
}

// body.v ramps to 20 m/s, battery.T from 20 C to 30 C (range 10 K); the model as written is off by
// 0.5 m/s and 1 K everywhere. Battery power alternates sign so the region map has two rows.
RecordingTraces trace(const std::string& file, bool held_out, std::size_t samples, double dt) {
  RecordingTraces t;
  t.file = file;
  t.held_out = held_out;
  t.signals = {"body.v", "battery.T"};
  t.measured.resize(2);
  t.before.resize(2);
  const double duration = (samples - 1) * dt;
  for (std::size_t k = 0; k < samples; ++k) {
    const double time = k * dt, f = time / duration;
    t.time.push_back(time);
    t.measured[0].push_back(20 * f);
    t.before[0].push_back(20 * f - 0.5);
    t.measured[1].push_back(293.15 + 10 * f);
    t.before[1].push_back(293.15 + 10 * f - 1);
    t.speed.push_back(20 * f);
    t.power.push_back(k % 2 ? 20e3 : -10e3);
  }
  if (held_out) t.after = t.measured;
  return t;
}

Diagnosis small_diagnosis() {
  Diagnosis d;
  d.traces.push_back(trace("fit.csv", false, 201, 0.5));
  d.traces.back().windows = {{20, 30}, {60, 70}};
  for (std::size_t k = 50; k < 56; ++k) d.traces.back().measured[0][k] = std::numeric_limits<double>::quiet_NaN();
  d.traces.push_back(trace("hold.csv", true, 201, 0.5));
  diagnose::Mismatch m;
  m.recording = "fit.csv";
  m.flagged = {"battery.T"};
  m.regions = {{"0-20 km/h", "battery.T", 1.0, 0.1, 120}, {"discharging", "battery.T", 1.0, 0.1, 100}};
  d.mismatches.push_back(m);
  diagnose::CandidateResult drag;
  drag.effect = "drag_torque", drag.component = "mgb", drag.parameters = {{"c0", "N*m", 1.25, 0.05}};
  drag.delta_bic = -40.0, drag.delta_bic_calibrated = -42.0, drag.holdout_gain_pct = 37.5, drag.energy_share_pct = 4.2, drag.passed = true;
  drag.reason = "passed every gate";
  d.candidates.push_back(drag);
  diagnose::CandidateResult load;
  load.effect = "constant_load", load.component = "battery", load.parameters = {{"P", "W", 310, 40}};
  load.delta_bic = -3.5, load.delta_bic_calibrated = -3.0, load.holdout_gain_pct = 1.5, load.energy_share_pct = 0.8, load.passed = false;
  load.reason = "held-out gain below 5 %";
  d.candidates.push_back(load);
  d.verdict = {"drag_torque", "mgb", "", {{"c0", "N*m", 1.25, 0.05}}, {"constant_load@battery"},
               "A drag torque on mgb explains the mismatch."};
  d.holdout_before.nrmse = {{"body.v", 0.0123}, {"battery.T", 0.0456}};
  d.holdout_after.nrmse = {{"body.v", 0.0111}, {"battery.T", 0.0222}};
  d.holdout_before.energy_error_pct = 3.21;
  d.holdout_after.energy_error_pct = 0.87;
  return d;
}

std::string markup_of(const std::string& html) { return test::without_script_text(html); }

// The text of each chart's <script class="chart-KIND"> (spec, data or x), in page order.
std::vector<std::string> chart_json(const std::string& html, const std::string& kind) {
  return test::script_texts(html, "chart-" + kind);
}

TEST(DiagnoseReport, IsSelfContained) {
  const std::string page = lever::cli::diagnosis_report_html(small_diagnosis(), "models/volt.toml");
  for (const char* fetch : {"fetch(", "XMLHttpRequest", "import("}) EXPECT_EQ(page.find(fetch), std::string::npos) << fetch;
  std::string html = markup_of(page);
  // The SVG namespace is a name, not a fetch; nothing else may point outside the page.
  const std::string ns = "xmlns=\"http://www.w3.org/2000/svg\"";
  for (std::size_t at = html.find(ns); at != std::string::npos; at = html.find(ns)) html.erase(at, ns.size());
  for (const char* outside : {"http", "src=", "href", "<link", "url(", "@import"})
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
}

TEST(DiagnoseReport, ShowsVerdictCandidatesAndHeldOutFigures) {
  const std::string html = lever::cli::diagnosis_report_html(small_diagnosis(), "models/volt.toml");
  for (const char* heading : {"<h2>Verdict</h2>", "<h2>Residual over time</h2>",
                              "<h2>Residual over the operating region</h2>",
                              "<h2>Held-out recordings, before and after</h2>", "<h2>Candidates</h2>"})
    EXPECT_NE(html.find(heading), std::string::npos) << heading;
  EXPECT_NE(html.find("A drag torque on mgb explains the mismatch."), std::string::npos);
  EXPECT_NE(html.find("c0 = 1.25 \u00b1 0.05 N*m"), std::string::npos);
  EXPECT_NE(html.find("constant_load@battery"), std::string::npos);
  for (const char* figure : {"0.0123", "0.0456", "0.0111", "0.0222", "3.21 %", "0.87 %"})
    EXPECT_NE(html.find(figure), std::string::npos) << figure;
  const std::string drag = row_of(html, "<tr class=\"candidate\" data-effect=\"drag_torque\"");
  const std::string load = row_of(html, "<tr class=\"candidate\" data-effect=\"constant_load\"");
  EXPECT_NE(drag.find(">drag_torque<"), std::string::npos);
  EXPECT_NE(drag.find(">passed<"), std::string::npos);
  EXPECT_NE(drag.find("-42.0"), std::string::npos) << "the delta BIC that ranks: against the calibrated model";
  EXPECT_EQ(drag.find("-40.0"), std::string::npos);
  EXPECT_NE(load.find(">constant_load<"), std::string::npos);
  EXPECT_NE(load.find(">failed<"), std::string::npos);
  EXPECT_NE(load.find("P = 310 \u00b1 40 W"), std::string::npos);
  EXPECT_EQ(count(html, "<tr class=\"candidate\""), 2u);
  EXPECT_NE(html.find("0-20 km/h"), std::string::npos) << "region bins table";
  EXPECT_NE(html.find("discharging"), std::string::npos);
}

// Several effects one round after another: each with its energy per recording, in MJ; the
// recordings' own defects in a table of their own, and a plain "none found" without any.
TEST(DiagnoseReport, ListsTheEffectsFoundAndTheRecordingDefects) {
  Diagnosis d = small_diagnosis();
  EXPECT_NE(lever::cli::diagnosis_report_html(d, "m.toml").find("None found"), std::string::npos);
  EXPECT_EQ(lever::cli::diagnosis_report_html(d, "m.toml").find("Effects found"), std::string::npos);
  diagnose::FoundEffect heater, hills;
  heater.verdict = {"ambient_load", "battery", "", {{"G_heat", "W/K", 150.5, 2.0}}, {}, ""};
  heater.evidence.delta_bic_calibrated = -120.0;
  heater.energy_J = {{"winter.csv", 1.5e6}, {"summer.csv", 0.0}};
  hills.verdict = {"grade_profile", "body", "", {{"scale", "", 0.96, 0.02}}, {}, ""};
  hills.evidence.delta_bic_calibrated = -35.0;
  hills.energy_J = {{"winter.csv", 0.25e6}};
  d.found = {heater, hills};
  d.defects = {{"winter.csv", {{"battery.v", "spike", 123.4, 123.4, 1, "one sample 15 V off"}}}, {"summer.csv", {}}};
  const std::string html = lever::cli::diagnosis_report_html(d, "m.toml");
  const std::string first = row_of(html, "<tr class=\"found\" data-effect=\"ambient_load\"");
  const std::string second = row_of(html, "<tr class=\"found\" data-effect=\"grade_profile\"");
  ASSERT_FALSE(first.empty());
  ASSERT_FALSE(second.empty());
  EXPECT_LT(html.find(first), html.find(second)) << "in the order found";
  EXPECT_NE(first.find("G_heat = 150.5 \u00b1 2 W/K"), std::string::npos) << first;
  EXPECT_NE(first.find("winter.csv 1.5"), std::string::npos) << first;
  EXPECT_NE(first.find("summer.csv 0"), std::string::npos) << first;
  EXPECT_NE(second.find("winter.csv 0.25"), std::string::npos) << second;
  EXPECT_EQ(html.find("None found"), std::string::npos);
  const std::string defect = row_of(html, "<tr class=\"defect\"");
  for (const char* cell : {">winter.csv<", ">battery.v<", ">spike<", ">123.4<", ">one sample 15 V off<"})
    EXPECT_NE(defect.find(cell), std::string::npos) << cell << " in " << defect;
  EXPECT_EQ(count(html, "<tr class=\"defect\""), 1u);
}

TEST(DiagnoseReport, OneBandPerFlaggedWindowInEachResidualPlot) {
  const std::string html = lever::cli::diagnosis_report_html(small_diagnosis(), "m.toml");
  // Two windows on the fitting recording's two signals; the held-out recording has none.
  std::size_t with_bands = 0, without = 0;
  for (const std::string& spec : chart_json(html, "spec")) {
    with_bands += spec.find("\"bands\":[[20,30],[60,70]]") != std::string::npos;
    without += spec.find("\"bands\":[]") != std::string::npos;
  }
  EXPECT_EQ(with_bands, 2u);
  EXPECT_EQ(without, 2u) << "the held-out recording's two charts";
}

TEST(DiagnoseReport, RegionMapCellsAreMeanResidualOverRange) {
  const std::string html = lever::cli::diagnosis_report_html(small_diagnosis(), "m.toml");
  // One map, for the one flagged signal: residual 1 K over a 10 K range is 10 % in every cell.
  EXPECT_EQ(count(html, "data-title=\"battery.T: mean residual over the operating region\""), 1u);
  EXPECT_EQ(count(html, "body.v: mean residual over the operating region"), 0u);
  std::size_t cells = 0;
  const std::string cell = "class=\"heat-cell\"";
  for (std::size_t at = html.find(cell); at != std::string::npos; at = html.find(cell, at + 1), ++cells) {
    const std::size_t value = html.find("data-value=\"", at) + 12;
    EXPECT_NEAR(std::strtod(html.c_str() + value, nullptr), 10.0, 1e-9);
  }
  EXPECT_GE(cells, 2u);
}

TEST(DiagnoseReport, NaNSamplesAreGapsNotText) {
  const std::string html = lever::cli::diagnosis_report_html(small_diagnosis(), "m.toml");
  const std::string markup = markup_of(html);
  EXPECT_EQ(markup.find("NaN"), std::string::npos);
  EXPECT_EQ(markup.find("nan"), std::string::npos);
  // body.v's six missing samples are six nulls in its residual chart (a gap in the line); battery.T has none.
  const std::vector<std::string> data = chart_json(html, "data");
  ASSERT_EQ(data.size(), 4u);
  for (const std::string& d : data) EXPECT_EQ(d.find("NaN"), std::string::npos);
  EXPECT_EQ(count(data[0], "null"), 6u);
  EXPECT_EQ(count(data[1], "null"), 0u);
}

TEST(DiagnoseReport, LongRecordingsKeepEverySampleInTheChartData) {
  // Three recordings of five signals, 20000 samples each (2000 s at 10 Hz).
  Diagnosis d = small_diagnosis();
  d.traces.clear();
  for (int r = 0; r < 3; ++r) {
    RecordingTraces t = trace("long" + std::to_string(r) + ".csv", r == 2, 20000, 0.1);
    t.signals = {"body.v", "battery.T", "battery.v", "battery.i", "battery.SOC"};
    t.measured.resize(5, t.measured[0]);
    t.before.resize(5, t.before[0]);
    if (t.held_out) t.after.resize(5, t.after[0]);
    if (!t.held_out) t.windows = {{100, 160}};
    d.traces.push_back(std::move(t));
  }
  const std::string html = lever::cli::diagnosis_report_html(d, "m.toml");
  // Every sample of every chart: 2 fitting recordings x 5 residuals and 1 held out x 5 (measured,
  // before, after), each column 20000 long; the time column once, shared by consecutive charts of
  // the same times (here the three recordings').
  const std::vector<std::string> data = chart_json(html, "data");
  ASSERT_EQ(data.size(), 15u);
  for (std::size_t k = 0; k < data.size(); ++k) EXPECT_EQ(count(data[k], ","), (k < 10 ? 1 : 3) * 20000u - 1) << k;
  const std::vector<std::string> times = chart_json(html, "x");
  ASSERT_EQ(times.size(), 1u);
  for (const std::string& t : times) EXPECT_EQ(count(t, ","), 20000u - 1);
  // Series at a float's precision keep the page to a few bytes a sample.
  EXPECT_LT(html.size(), 7'000'000u);
  std::cout << "report of 3 x 5 x 20000 samples: " << html.size() << " bytes\n";
}

}  // namespace
}  // namespace lever
