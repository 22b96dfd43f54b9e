// Writes lever diagnose's report.html for a Diagnosis made by hand, so the browser tests and the
// first-paint benchmark open a real report without running a diagnosis:
//   lever_sample_report OUT.html [RECORDINGS [SECONDS [HZ]]]
// RECORDINGS recordings (the last held out) of five signals at HZ over SECONDS; the model as
// written is 0.5 m/s slow and 1 K cool everywhere, battery.T is flagged, windows at 20-30 s and
// 60-70 s of each fitting recording.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>

#include "apps/lever/diagnose_report.hpp"

using lever::diagnose::Diagnosis;
using lever::diagnose::RecordingTraces;

namespace {

RecordingTraces trace(const std::string& file, bool held_out, std::size_t samples, double dt) {
  RecordingTraces t;
  t.file = file;
  t.held_out = held_out;
  t.signals = {"body.v", "battery.T", "battery.v", "battery.i", "battery.SOC"};
  t.measured.resize(5);
  t.before.resize(5);
  for (std::size_t k = 0; k < samples; ++k) {
    const double time = k * dt, f = time / ((samples - 1) * dt);
    const double v = 10 + 8 * std::sin(2 * std::numbers::pi * time / 120);
    t.time.push_back(time);
    const double m[5] = {v, 293.15 + 10 * f, 360 - 0.4 * v, 40 * std::sin(time / 7), 0.8 - 0.1 * f};
    const double b[5] = {v - 0.5, 293.15 + 10 * f - 1, 360 - 0.4 * v, 40 * std::sin(time / 7), 0.8 - 0.1 * f};
    for (int s = 0; s < 5; ++s) t.measured[s].push_back(m[s]), t.before[s].push_back(b[s]);
    t.speed.push_back(v);
    t.power.push_back(k % 2 ? 20e3 : -10e3);
  }
  if (held_out) t.after = t.measured;
  else t.windows = {{20, 30}, {60, 70}};
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: lever_sample_report OUT.html [RECORDINGS [SECONDS [HZ]]]\n";
    return 2;
  }
  const int recordings = argc > 2 ? std::atoi(argv[2]) : 2;
  const double seconds = argc > 3 ? std::atof(argv[3]) : 100, hz = argc > 4 ? std::atof(argv[4]) : 2;
  Diagnosis d;
  for (int r = 0; r < recordings; ++r)
    d.traces.push_back(trace("trip" + std::to_string(r + 1) + ".csv", r + 1 == recordings && recordings > 1,
                             static_cast<std::size_t>(seconds * hz) + 1, 1 / hz));
  lever::diagnose::Mismatch m;
  m.recording = "trip1.csv";
  m.flagged = {"battery.T"};
  d.mismatches.push_back(m);
  d.verdict.effect = "none";
  d.verdict.explanation = "A sample report (tests/browser/sample_report.cpp).";
  std::ofstream(argv[1]) << lever::cli::diagnosis_report_html(d, "sample.toml");
  return 0;
}
