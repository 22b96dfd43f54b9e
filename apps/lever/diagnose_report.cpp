#include "apps/lever/diagnose_report.hpp"
#include "diagnose/verdict_words.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/lever/diagnose_figures.hpp"
#include "apps/lever/plot_page.hpp"
#include "apps/lever/svg_writer.hpp"

namespace lever::cli {
namespace {

// The report's tables; the charts' own look comes with the page (plot_page.css).
const char* kStyle =
    "table{border-collapse:collapse;font-size:13px;margin:0 0 18px 0}"
    "td,th{border-bottom:1px solid #ddd;padding:3px 10px;text-align:left;vertical-align:top}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}"
    "td.passed{color:#2b8a3e;font-weight:bold}td.failed{color:#b2182b}"
    "p.verdict{font-size:15px}";

// A figure for a table; NaN and infinities (no data) read "n/a", never "nan".
std::string number(double v, const char* format = "%.4g") {
  if (!std::isfinite(v)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string parameter_text(const diagnose::FittedParameter& p) { return diagnose::parameter_words(p, "\u00b1"); }

std::string parameters_text(const std::vector<diagnose::FittedParameter>& parameters) {
  std::string out;
  for (const diagnose::FittedParameter& p : parameters) out += (out.empty() ? "" : "; ") + parameter_text(p);
  return out.empty() ? "none" : out;
}

void row(SvgWriter& html, const std::vector<std::string>& cells, const std::vector<bool>& numeric = {},
         const Attributes& attributes = {}) {
  html.open("tr", attributes);
  for (std::size_t k = 0; k < cells.size(); ++k)
    html.text("td", k < numeric.size() && numeric[k] ? Attributes{{"class", "num"}} : Attributes{}, cells[k]);
  html.close();
}

void header(SvgWriter& html, const std::vector<std::string>& heads) {
  html.open("tr");
  for (const std::string& h : heads) html.text("th", {}, h);
  html.close();
}

void holdout_table(SvgWriter& html, const diagnose::Diagnosis& d) {
  std::vector<std::string> signals;
  for (const auto* figures : {&d.holdout_before, &d.holdout_after})
    for (const auto& [name, value] : figures->nrmse)
      if (std::find(signals.begin(), signals.end(), name) == signals.end()) signals.push_back(name);
  if (signals.empty() && !d.holdout_before.energy_error_pct) {
    html.text("p", {}, "No held-out recordings: no before/after figures.");
    return;
  }
  const auto nrmse = [](const diagnose::HoldoutFigures& f, const std::string& s) {
    const auto it = f.nrmse.find(s);
    return it == f.nrmse.end() ? std::string("n/a") : number(it->second);
  };
  const auto energy = [](const diagnose::HoldoutFigures& f) {
    return f.energy_error_pct ? number(*f.energy_error_pct, "%.3g") + " %" : std::string("n/a");
  };
  html.open("table", {{"class", "holdout"}});
  header(html, {"held-out figure", "model as written", "revised model"});
  for (const std::string& s : signals)
    row(html, {"NRMSE " + s, nrmse(d.holdout_before, s), nrmse(d.holdout_after, s)}, {false, true, true},
        {{"data-signal", s}});
  row(html, {"battery-energy error", energy(d.holdout_before), energy(d.holdout_after)}, {false, true, true});
  html.close();
}

// Every effect found, one round after another, with the energy it draws over each recording.
void found_section(SvgWriter& html, const diagnose::Diagnosis& d) {
  if (d.found.empty()) return;
  html.text("h3", {}, "Effects found, in the order found");
  html.open("table", {{"class", "found"}});
  header(html, {"round", "effect", "component", "parameters (as last refitted)", "delta BIC (calibrated)", "energy [MJ] per recording"});
  for (std::size_t k = 0; k < d.found.size(); ++k) {
    const diagnose::FoundEffect& f = d.found[k];
    std::string energy;
    for (const auto& [file, joules] : f.energy_J)
      energy += (energy.empty() ? "" : ", ") + file + " " + number(joules / 1e6, "%.3g");
    html.open("tr", {{"class", "found"}, {"data-effect", f.verdict.effect}});
    for (const std::string& cell : {std::to_string(k + 1), f.verdict.effect, f.verdict.component,
                                    parameters_text(f.verdict.parameters), number(f.evidence.delta_bic_calibrated, "%.1f"), energy})
      html.text("td", {}, cell);
    html.close();
  }
  html.close();
}

// What the recordings' own faults were: found, excluded from every fit, never explained.
void defects_section(SvgWriter& html, const diagnose::Diagnosis& d) {
  html.text("h2", {}, "Recording defects");
  bool any = false;
  for (const auto& [file, defects] : d.defects) any = any || !defects.empty();
  if (!any) {
    html.text("p", {}, "None found: no gap, spike, interpolated or stuck stretch in any recording.");
    return;
  }
  html.text("p", {}, "Excluded from every fit and gate as missing samples, not explained as physics.");
  html.open("table", {{"class", "defects"}});
  header(html, {"recording", "channel", "kind", "from [s]", "to [s]", "samples", "what"});
  for (const auto& [file, defects] : d.defects)
    for (const diagnose::RecordingDefect& x : defects)
      row(html, {file, x.channel.empty() ? "(time)" : x.channel, x.kind, number(x.t_start), number(x.t_end),
                 std::to_string(x.samples), x.detail},
          {false, false, false, true, true, true, false}, {{"class", "defect"}});
  html.close();
}

// Each recording's battery-energy error before and after, fitted ones marked in-sample, the one
// the effects move most first; the after figure is the revised netlist replayed (`lever simulate
// model_revised.toml --replay RECORDING`).
void recordings_table(SvgWriter& html, const diagnose::Diagnosis& d) {
  if (d.found.empty() || d.recordings.empty()) return;
  const auto order = diagnose::recordings_by_effect_share(d);
  const auto pct = [](const std::optional<double>& v) { return v ? number(*v, "%.3g") + " %" : std::string("n/a"); };
  html.text("h3", {}, "Battery energy per recording, before and after (the revised model replayed)");
  html.open("table", {{"class", "recordings"}});
  header(html, {"recording", "role", "model as written", "revised model", "noise allows", "effects' energy [MJ]"});
  for (const diagnose::RecordingFigures* r : order)
    row(html,
        {r->before.recording, r->held_out ? "held out" : "fitted (in-sample)", pct(r->before.energy_error_pct),
         r->after ? pct(r->after->energy_error_pct) : std::string("n/a"), number(r->allowed_energy_pct, "%.2g") + " %",
         r->effect_energy_J ? number(*r->effect_energy_J / 1e6, "%.3g") : std::string("n/a")},
        {false, false, true, true, true, true}, {{"class", "recording"}});
  html.close();
}

void verdict_section(SvgWriter& html, const diagnose::Diagnosis& d) {
  const diagnose::Verdict& v = d.verdict;
  html.text("h2", {}, "Verdict");
  html.text("p", {{"class", "verdict"}}, v.explanation);
  html.open("table", {{"class", "verdict"}});
  row(html, {"effect", v.effect});
  if (!v.component.empty()) row(html, {"component", v.component});
  if (!v.channel.empty()) row(html, {"channel", v.channel});
  if (!v.parameters.empty()) row(html, {"parameters", parameters_text(v.parameters)});
  if (!v.indistinguishable.empty()) {
    std::string set;
    for (const std::string& s : v.indistinguishable) set += (set.empty() ? "" : ", ") + s;
    row(html, {"fit the data as well", set});
    for (const std::string& why : v.separations) row(html, {"what would separate them", why});
  }
  html.close();
  if (!v.why.empty()) html.text("p", {{"class", "why"}}, "Why it won: " + v.why);
  found_section(html, d);
  recordings_table(html, d);
  html.text("h3", {}, "Held-out figures, before and after");
  holdout_table(html, d);
}

void time_section(ChartPage& html, const diagnose::Diagnosis& d) {
  html.text("h2", {}, "Residual over time");
  html.text("p", {}, "Measured minus simulated (model as written); shaded: the flagged mismatch windows.");
  for (const diagnose::RecordingTraces& t : d.traces) {
    if (t.held_out) continue;
    html.text("h3", {}, t.file);
    for (const LineFigure& f : residual_figures(t)) html.figure(f);
  }
}

std::vector<std::string> flagged_signals(const diagnose::Diagnosis& d) {
  std::vector<std::string> out;
  for (const diagnose::Mismatch& m : d.mismatches)
    for (const std::string& s : m.flagged)
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  return out;
}

void region_section(ChartPage& html, const diagnose::Diagnosis& d) {
  html.text("h2", {}, "Residual over the operating region");
  const std::vector<std::string> flagged = flagged_signals(d);
  if (flagged.empty()) html.text("p", {}, "No signal was flagged in the fitting recordings.");
  for (const std::string& s : flagged) html.figure(region_figure(d.traces, s));
  bool any = false;
  for (const diagnose::Mismatch& m : d.mismatches) any = any || !m.regions.empty();
  if (!any) return;
  html.text("h3", {}, "Region bins");
  html.open("table", {{"class", "regions"}});
  header(html, {"recording", "signal", "bin", "mean residual", "mean residual [% of scale]", "samples"});
  for (const diagnose::Mismatch& m : d.mismatches)
    for (const diagnose::RegionBin& b : m.regions) {
      const DisplayUnit unit = display_unit(b.signal);  // a residual: scaled, never offset
      const std::string residual = number(b.mean_residual / unit.scale) + (unit.label.empty() ? "" : " " + unit.label);
      row(html,
          {m.recording, b.signal, b.bin, residual, number(100 * b.mean_normalised, "%.3g"), std::to_string(b.samples)},
          {false, false, false, true, true, true});
    }
  html.close();
}

void holdout_section(ChartPage& html, const diagnose::Diagnosis& d) {
  html.text("h2", {}, "Held-out recordings, before and after");
  bool any = false;
  for (const diagnose::RecordingTraces& t : d.traces) {
    if (!t.held_out) continue;
    any = true;
    html.text("h3", {}, t.file);
    for (const LineFigure& f : holdout_figures(t)) html.figure(f);
  }
  if (!any) html.text("p", {}, "No held-out recordings.");
}

void candidates_section(SvgWriter& html, const diagnose::Diagnosis& d) {
  html.text("h2", {}, "Candidates");
  if (d.candidates.empty()) {
    html.text("p", {}, "No candidate effects were fitted.");
    return;
  }
  html.open("table", {{"class", "candidates"}});
  header(html, {"effect", "component", "channel", "parameters", "delta BIC (calibrated)", "held-out gain [%]",
                "energy share [%]", "gates", "reason"});
  for (const diagnose::CandidateResult& c : d.candidates) {
    html.open("tr", {{"class", "candidate"}, {"data-effect", c.effect}});
    html.text("td", {}, c.effect);
    html.text("td", {}, c.component);
    html.text("td", {}, c.channel);
    html.text("td", {}, parameters_text(c.parameters));
    html.text("td", {{"class", "num"}}, number(c.delta_bic_calibrated, "%.1f"));
    html.text("td", {{"class", "num"}}, diagnose::gain_cell(c.holdout_gain_pct));
    html.text("td", {{"class", "num"}}, number(c.energy_share_pct, "%.3g"));
    html.text("td", {{"class", c.passed ? "passed" : "failed"}}, c.passed ? "passed" : "failed");
    html.text("td", {}, c.reason);
    html.close();
  }
  html.close();
}

}  // namespace

std::string diagnosis_report_html(const diagnose::Diagnosis& d, const std::string& model_path) {
  ChartPage html(model_path + " - lever diagnose", PageLook{kStyle});
  html.text("h1", {}, "lever diagnose: " + model_path);
  verdict_section(html, d);
  defects_section(html, d);
  time_section(html, d);
  region_section(html, d);
  holdout_section(html, d);
  candidates_section(html, d);
  return html.finish();
}

}  // namespace lever::cli
