// proof.md: the per-case table, the summary figures and the detection curves of the proof.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "bench/concealed/detection_curve.hpp"
#include "bench/concealed/effects.hpp"
#include "bench/concealed/harness.hpp"

namespace lever::concealed {
namespace {

std::string fmt(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}
std::string fmt(const std::optional<double>& x, const char* format = "%.2f") { return x ? fmt(format, *x) : "-"; }
std::string share(int n, int total) {
  return std::to_string(n) + "/" + std::to_string(total) + (total ? fmt(" (%.0f %%)", 100.0 * n / total) : "");
}
// A markdown table cell: a '|' of the text would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string size_text(double x) { return fmt(x >= 100 ? "%.0f" : x >= 1 ? "%.3g" : "%.2g", x); }

std::string verdict(const CaseResult& r) {
  if (!r.error.empty()) return "error: " + r.error.substr(0, 60);
  std::string v = r.effect + " @ " + (r.component.empty() ? "-" : r.component);
  if (!r.channel.empty()) v += " (" + r.channel + ")";
  for (const std::string& alike : r.indistinguishable) v += (&alike == &r.indistinguishable.front() ? "; alike: " : ", ") + alike;
  for (const std::string& more : r.later) v += "; then " + more;
  return v;
}

std::string cycles(const CaseFiles& c, bool held_out) {
  std::string out;
  for (const RecordingInfo& r : c.recordings)
    if (r.held_out == held_out) out += (out.empty() ? "" : ",") + std::filesystem::path(r.path).stem().string();
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One row of a detection-curve table.
std::string curve_row(const std::string& label, const std::string& kind, const std::vector<CurveCase>& cases) {
  const SizeRange& range = size_range(kind);
  const DetectionCurve d = detection_curve(cases, range.grows);
  std::string at = "not reached";
  if (d.threshold) {
    at = std::string(range.grows ? ">= " : "<= ") + size_text(*d.threshold) + " (" + std::to_string(d.at_or_above) + " cases";
    at += d.whole_range ? ", all drawn)" : ")";
  }
  return "| " + label + " | " + range.name + " | " + size_text(range.lo) + "-" + size_text(range.hi) + " | " +
         share(d.named, d.cases) + " | " + at + " | " + (d.threshold ? fmt("%.2f", d.moved_pct) : "-") + " | " +
         (d.threshold ? fmt(d.energy_after) : "-") + " |\n";
}

}  // namespace

std::string proof_markdown(const std::vector<CaseFiles>& cases, const std::vector<CaseResult>& results,
                           const std::string& header) {
  std::ostringstream out;
  out << "# Proof of `lever diagnose`: concealed effects\n\n" << header << "\n"
      << "| case | kind | channels | fit / held out | size | moved % fit / held out | verdict | parameter errors | "
         "held-out energy error before/after % (worst recording) | CPU s |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
  int library = 0, named = 0, top1 = 0, component = 0, parameters = 0, errors = 0;
  int matters = 0, matters_named_ok = 0, outside = 0, outside_template = 0, outside_discovered = 0;
  int outside_unexplained = 0, outside_none = 0, nulls = 0, false_positives = 0, null_unexplained = 0, second = 0;
  std::map<std::string, std::pair<int, int>> by_set;  // named, cases
  std::map<std::string, std::vector<CurveCase>> curves;
  std::map<std::pair<std::string, std::string>, std::vector<CurveCase>> curves_by_set;
  std::vector<double> cpu;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseFiles& c = cases[k];
    const Truth& t = c.truth;
    const CaseResult& r = results[k];
    const Score s = score(c, r);
    std::optional<double> before_worst, after_worst;
    for (const auto& [file, e] : r.holdout_energy) {
      if (!before_worst || std::abs(e.first) > std::abs(*before_worst)) before_worst = e.first;
      if (!after_worst || std::abs(e.second) > std::abs(*after_worst)) after_worst = e.second;
    }
    out << "| " << std::filesystem::path(c.dir).filename().string() << " | " << t.kind << " | " << c.channels << " | "
        << cycles(c, false) << " / " << cycles(c, true) << " | "
        << (t.effect == "none" ? "-" : cell(size_text(t.size) + " " + t.size_name)) << " | " << fmt("%.2f", s.moved_fit_pct)
        << " / " << fmt("%.2f", s.moved_holdout_pct) << " | " << cell(verdict(r)) << " | " << s.parameter_text << " | "
        << fmt(before_worst, "%+.2f") << " / " << fmt(after_worst, "%+.2f") << " | " << fmt("%.1f", r.cpu_seconds)
        << " |\n";
    if (!r.error.empty()) ++errors;
    else cpu.push_back(r.cpu_seconds);
    if (t.effect == "none") {
      ++nulls;
      false_positives += s.false_positive;
      null_unexplained += s.null_unexplained;
      continue;
    }
    second += !r.later.empty();
    by_set[c.channels].first += s.named;
    by_set[c.channels].second += 1;
    const CurveCase point{t.size, s.named, std::max(s.moved_fit_pct, s.moved_holdout_pct), s.energy_after_pct};
    curves[t.kind].push_back(point);
    curves_by_set[{t.kind, c.channels}].push_back(point);
    if (s.energy_matters) {
      ++matters;
      matters_named_ok += s.named && s.energy_ok;
    }
    if (t.in_library) {
      ++library;
      named += s.named;
      top1 += s.top1;
      component += s.component;
      parameters += s.parameters;
    } else {
      ++outside;
      outside_template += s.template_name;
      outside_discovered += s.named;
      outside_unexplained += r.error.empty() && r.effect == "unexplained";
      outside_none += r.error.empty() && r.effect == "none";
    }
  }
  out << "\n## Summary\n\n"
      << "- library effect cases: " << library << "\n"
      << "  - right effect, or it within the verdict's set of effects the data fit alike: " << share(named, library) << "\n"
      << "  - right effect (top-1): " << share(top1, library) << "\n"
      << "  - right component: " << share(component, library) << "\n"
      << "  - parameters within 15 % (T_on, T_off within 1 K), of the top-1 cases: " << share(parameters, top1) << "\n"
      << "- out-of-library cases: " << outside << "\n"
      << "  - given a template's name (never right): " << share(outside_template, outside) << "\n"
      << "  - a discovered form at the right component: " << share(outside_discovered, outside) << "\n"
      << "  - unexplained: " << share(outside_unexplained, outside) << "; none: " << share(outside_none, outside) << "\n"
      << "- cases whose effect moves a held-out recording's energy by >= 2 %: " << matters << "\n"
      << "  - named, and every held-out energy error under 2 % after: " << share(matters_named_ok, matters) << "\n"
      << "- a second effect named in a later round (each case conceals one): " << share(second, library + outside) << "\n"
      << "- null cases: " << nulls << "\n"
      << "  - an effect named (false positive): " << share(false_positives, nulls) << "\n"
      << "  - unexplained: " << share(null_unexplained, nulls) << "\n"
      << "- diagnosis errors (threw): " << errors << "\n"
      << "- CPU time per case (its time on one core): median " << fmt("%.1f", median(cpu)) << " s, max "
      << fmt("%.1f", cpu.empty() ? 0.0 : *std::max_element(cpu.begin(), cpu.end())) << " s\n"
      << "\n| channel set | named |\n|---|---|\n";
  for (const auto& [set, n] : by_set) out << "| " << set << " | " << share(n.first, n.second) << " |\n";

  const char* curve_header =
      " | size | range drawn | named | size named in 90 % of the cases at least that strong | energy moved there, "
      "% | held-out energy error left, max % |\n|---|---|---|---|---|---|---|\n";
  out << "\n## Detection curves\n\nNamed: the right effect or it within the verdict's set (library); a discovered "
         "form at the right component (out of the library). \"Energy moved there\": the largest share of a "
         "recording's battery energy the threshold case moves.\n\n| kind"
      << curve_header;
  for (const auto& [kind, points] : curves) out << curve_row(kind, kind, points);
  out << "\n| kind, channel set" << curve_header;
  for (const auto& [key, points] : curves_by_set) out << curve_row(key.first + ", " + key.second, key.first, points);
  return out.str();
}

}  // namespace lever::concealed
