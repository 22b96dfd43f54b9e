// lever simulate --plot: the page is well-formed; the time series' chart data are every sample of
// the signals, in the display unit asked for; operating points, the efficiency shading and bars
// are where the signals, the loss table and the summary put them; bad [plots] are InputErrors at
// their file:line. SVG pixels are mapped back to values through the ranges the file itself
// declares on each plot's frame, so a wrong transform, range or unit shows. (What the charts do
// in a browser: tests/browser/charts.test.mjs.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "support/chart_page.hpp"
#include "support/run_lever.hpp"

namespace lever {
namespace {

using test::chart_columns;
using test::read_file;
using test::script_texts;
using test::without_script_text;
using test::run_lever;
using test::ScratchDirectory;
using test::test_model;

// --- a minimal XML reader: enough for what lever's own writer emits ---

struct Element {
  std::string tag;
  std::map<std::string, std::string> attributes;
  std::string text;  // the character data right after the start tag, unescaped
  int plot = -1;     // index of the enclosing <svg class="plot">, -1 outside any

  bool has(const std::string& name) const { return attributes.count(name) > 0; }
  const std::string& at(const std::string& name) const { return attributes.at(name); }
  double number(const std::string& name) const { return std::strtod(at(name).c_str(), nullptr); }
};

std::string unescape(std::string s) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities)
    for (std::size_t at; (at = s.find(from)) != std::string::npos;) s.replace(at, std::strlen(from), to);
  return s;
}

// Every element in document order, script text left out. Fails the test on an unbalanced or
// malformed tag.
std::vector<Element> parse_markup(const std::string& page) {
  const std::string doc = without_script_text(page);
  std::vector<Element> out;
  std::vector<std::string> open;
  std::vector<int> plot_stack;  // for each open <svg>: its plot index (or the enclosing one)
  int plots = 0;
  std::size_t at = 0;
  while ((at = doc.find('<', at)) != std::string::npos) {
    const std::size_t end = doc.find('>', at);
    if (end == std::string::npos) {
      ADD_FAILURE() << "unterminated tag at " << at;
      break;
    }
    const std::string inside = doc.substr(at + 1, end - at - 1);
    at = end + 1;
    if (inside.empty() || inside[0] == '!' || inside[0] == '?') continue;  // doctype, XML declaration
    if (inside[0] == '/') {
      const std::string name = inside.substr(1);
      if (open.empty() || open.back() != name) {
        ADD_FAILURE() << "</" << name << "> closes <" << (open.empty() ? "nothing" : open.back()) << ">";
        return out;
      }
      open.pop_back();
      if (name == "svg") plot_stack.pop_back();
      continue;
    }
    const bool self_closing = inside.back() == '/';
    std::istringstream in(self_closing ? inside.substr(0, inside.size() - 1) : inside);
    Element e;
    in >> e.tag;
    // name="value" pairs; values never hold a quote (the writer escapes it).
    std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::size_t p = 0; (p = rest.find('=', p)) != std::string::npos;) {
      std::size_t name_start = rest.rfind(' ', p);
      name_start = name_start == std::string::npos ? 0 : name_start + 1;
      const std::size_t close = rest.find('"', p + 2);
      EXPECT_EQ(rest[p + 1], '"') << "unquoted attribute in <" << inside << ">";
      e.attributes[rest.substr(name_start, p - name_start)] = unescape(rest.substr(p + 2, close - p - 2));
      p = close + 1;
    }
    if (e.tag == "svg") {
      const bool is_plot = e.has("class") && e.at("class") == "plot";
      plot_stack.push_back(is_plot ? plots++ : (plot_stack.empty() ? -1 : plot_stack.back()));
    }
    e.plot = plot_stack.empty() ? -1 : plot_stack.back();
    if (!self_closing) {
      open.push_back(e.tag);
      e.text = unescape(doc.substr(at, doc.find('<', at) - at));
    } else if (e.tag == "svg") {
      plot_stack.pop_back();
    }
    out.push_back(std::move(e));
  }
  EXPECT_TRUE(open.empty()) << "<" << (open.empty() ? "" : open.back()) << "> left open";
  return out;
}

std::vector<const Element*> select(const std::vector<Element>& doc, int plot, const std::string& tag,
                                   const std::string& cls = "") {
  std::vector<const Element*> out;
  for (const Element& e : doc)
    if (e.plot == plot && e.tag == tag && (cls.empty() || (e.has("class") && e.at("class") == cls)))
      out.push_back(&e);
  return out;
}

// The figures' titles, charts and SVG alike, in page order.
std::vector<std::string> titles(const std::vector<Element>& doc) {
  std::vector<std::string> out;
  for (const Element& e : doc)
    if (e.tag == "figure" && e.has("data-title")) out.push_back(e.at("data-title"));
  return out;
}

int plot_count(const std::vector<Element>& doc) {
  int n = 0;
  for (const Element& e : doc) n += e.tag == "svg" && e.has("class") && e.at("class") == "plot";
  return n;
}

// The inverse of the plot's axis transform, from the frame's pixels and declared ranges.
struct Axes {
  double left, top, width, height, x_lo, x_hi, y_lo, y_hi, y2_lo = 0, y2_hi = 1;
  explicit Axes(const Element& frame)
      : left(frame.number("x")), top(frame.number("y")), width(frame.number("width")),
        height(frame.number("height")), x_lo(frame.number("data-x-lo")), x_hi(frame.number("data-x-hi")),
        y_lo(frame.number("data-y-lo")), y_hi(frame.number("data-y-hi")) {
    if (frame.has("data-y2-lo")) y2_lo = frame.number("data-y2-lo"), y2_hi = frame.number("data-y2-hi");
  }
  double x(double px) const { return x_lo + (px - left) / width * (x_hi - x_lo); }
  double y(double py) const { return y_lo + (top + height - py) / height * (y_hi - y_lo); }
  double y2(double py) const { return y2_lo + (top + height - py) / height * (y2_hi - y2_lo); }
  double half_pixel_x() const { return 0.5 * (x_hi - x_lo) / width; }
  double half_pixel_y() const { return 0.5 * (y_hi - y_lo) / height; }
  double half_pixel_y2() const { return 0.5 * (y2_hi - y2_lo) / height; }
};

const Element& frame_of(const std::vector<Element>& doc, int plot) {
  const auto frames = select(doc, plot, "rect", "frame");
  EXPECT_EQ(frames.size(), 1u);
  return *frames.at(0);
}

// The signals of plots_signals.toml.
double ramp(double t) { return t < 1 ? 0 : t < 5 ? 2 * (t - 1) / 4 : 2; }
double sine(double t) { return 1.5 * std::sin(2 * std::numbers::pi * 0.25 * t); }

// Runs `lever simulate MODEL --plot DIR/NAME` and returns the file's text.
std::string plot_file(const ScratchDirectory& dir, const std::string& model, const std::string& name,
                      std::vector<std::string> extra = {}) {
  std::vector<std::string> arguments = {"simulate", model, "-o", dir.file("run.csv"), "--plot", dir.file(name)};
  arguments.insert(arguments.end(), extra.begin(), extra.end());
  const test::CliRun run = run_lever(arguments);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return read_file(dir.file(name));
}

TEST(Plots, HtmlPageIsWellFormedWithAChartPerPlotTheTitlesAndTheSummary) {
  const ScratchDirectory dir;
  const std::string html = plot_file(dir, test_model("plots_signals.toml"), "signals.html");
  const std::vector<Element> doc = parse_markup(html);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(titles(doc), (std::vector<std::string>{"Ramp and sine", "Ramp in percent", "Areas"}));
  EXPECT_EQ(script_texts(html, "chart-spec").size(), 2u) << "two time-series charts";
  EXPECT_EQ(plot_count(doc), 1) << "the bars stay SVG";
  EXPECT_EQ(select(doc, -1, "table", "summary").size(), 1u);
  // Self-contained: uPlot and the page's script inline, nothing loaded from elsewhere.
  const std::string markup = without_script_text(html);
  for (const char* outside : {"<link", "href=", "src=", "url(", "@import"})
    EXPECT_EQ(markup.find(outside), std::string::npos) << outside;
  for (const char* fetch : {"fetch(", "XMLHttpRequest", "import("})
    EXPECT_EQ(html.find(fetch), std::string::npos) << fetch;
  EXPECT_NE(html.find("var uPlot="), std::string::npos) << "uPlot embedded";
  EXPECT_EQ(dir.entries().size(), 2u) << "no temporary file left beside the plot and the CSV";
}

TEST(Plots, SvgOutputIsGoneWithTheHandDrawnLines) {
  const ScratchDirectory dir;
  const test::CliRun run = run_lever({"simulate", test_model("plots_signals.toml"), "-o", dir.file("run.csv"),
                                      "--plot", dir.file("plots.svg")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(".html or .png"), std::string::npos) << run.err;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Plots, ChartDataAreEverySampleOfTheRampAndTheSine) {
  const ScratchDirectory dir;
  const std::string html = plot_file(dir, test_model("plots_signals.toml"), "s.html");
  const std::vector<std::string> specs = script_texts(html, "chart-spec");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_NE(specs[0].find("{\"label\":\"ramp.y\",\"unit\":\"\",\"axis\":0,\"role\":\"line\"}"), std::string::npos)
      << specs[0];
  EXPECT_NE(specs[0].find("{\"label\":\"sine.y\",\"unit\":\"\",\"axis\":1,\"role\":\"line\"}"), std::string::npos)
      << specs[0];
  const auto columns = chart_columns(html, 0);
  ASSERT_EQ(columns.size(), 3u) << "time, ramp, sine";
  // All 10,001 rows (the page thins only what it draws), each the signal at its time to a float's
  // precision.
  ASSERT_EQ(columns[0].size(), 10001u);
  for (std::size_t k = 0; k < columns[0].size(); ++k) {
    const double t = columns[0][k];
    EXPECT_NEAR(t, 0.001 * k, 1e-9);
    EXPECT_NEAR(columns[1][k], ramp(t), 1e-6) << t;
    EXPECT_NEAR(columns[2][k], sine(t), 1e-6) << t;
  }
}

TEST(Plots, ADisplayUnitConvertsTheValuesAndLabelsTheAxis) {
  const ScratchDirectory dir;
  const std::string html = plot_file(dir, test_model("plots_signals.toml"), "s.html");
  const std::string spec = script_texts(html, "chart-spec").at(1);
  EXPECT_NE(spec.find("\"axes\":[{\"label\":\"ramp.y\",\"unit\":\"%\"}]"), std::string::npos) << spec;
  const auto columns = chart_columns(html, 1);
  ASSERT_EQ(columns.size(), 2u);
  for (std::size_t k = 0; k < columns[0].size(); k += 97) EXPECT_NEAR(columns[1][k], 100 * ramp(columns[0][k]), 1e-4);
}

TEST(Plots, ATargetIsDrawnAsTheReferenceUnderTheLineThatFollowsIt) {
  const ScratchDirectory dir;
  const std::string html =
      plot_file(dir, test::source_path("models/volt_ev.toml"), "volt.html", {"--stop-time", "20"});
  const std::string speed = script_texts(html, "chart-spec").at(0);
  EXPECT_NE(speed.find("\"label\":\"cycle.v_target\",\"unit\":\"km/h\",\"axis\":0,\"role\":\"reference\""),
            std::string::npos)
      << speed;
  EXPECT_NE(speed.find("\"label\":\"body.v\",\"unit\":\"km/h\",\"axis\":0,\"role\":\"line\""), std::string::npos)
      << speed;
}

TEST(Plots, BarsEqualTheSummaryGroup) {
  const ScratchDirectory dir;
  const std::vector<Element> doc = parse_markup(plot_file(dir, test_model("plots_signals.toml"), "s.html"));
  const Axes axes(frame_of(doc, 0));
  const auto bars = select(doc, 0, "rect", "bar");
  ASSERT_EQ(bars.size(), 2u) << "area.ramp and area.late; not peak, outside the group";
  const std::map<std::string, double> expected = {{"ramp", 14.0}, {"late", 0.25}};
  for (const Element* bar : bars) {
    const double value = expected.at(bar->at("data-name"));
    EXPECT_NEAR(bar->number("data-value"), value, 1e-6);
    // The bar runs from zero to the value on the declared axis.
    EXPECT_NEAR(axes.x(bar->number("x")), 0.0, axes.half_pixel_x());
    EXPECT_NEAR(axes.x(bar->number("x") + bar->number("width")), value, axes.half_pixel_x());
  }
}

TEST(Plots, OperatingPointSitsAtItsSpeedAndTorque) {
  const ScratchDirectory dir;
  const std::vector<Element> doc = parse_markup(plot_file(dir, test_model("plots_machine.toml"), "m.html"));
  EXPECT_EQ(titles(doc), std::vector<std::string>{"Held operating point"});
  const Axes axes(frame_of(doc, 0));
  const auto points = select(doc, 0, "circle", "point");
  ASSERT_FALSE(points.empty());
  const double rpm = 150.0 * 60 / (2 * std::numbers::pi);  // 1432.39
  for (const Element* p : points) {
    EXPECT_NEAR(axes.x(p->number("cx")), rpm, axes.half_pixel_x());
    EXPECT_NEAR(axes.y(p->number("cy")), 60.0, axes.half_pixel_y());
  }
  EXPECT_EQ(points.size(), 1u) << "one held point, drawn once";
}

TEST(Plots, EfficiencyShadingIsTheLossTablesEfficiencyAtEachGridNode) {
  const ScratchDirectory dir;
  const std::vector<Element> doc = parse_markup(plot_file(dir, test_model("plots_machine.toml"), "m.html"));
  const Axes axes(frame_of(doc, 0));
  const auto cells = select(doc, 0, "rect", "map-cell");
  EXPECT_EQ(cells.size(), 15u) << "3 speeds x 5 torques in plots_loss.csv";
  // (w, tau) -> expected efficiency, from the table by hand: motoring P/(P + loss), generating (P + loss)/P.
  const std::map<std::pair<double, double>, double> expected = {
      {{100, 50}, 5000.0 / (5000 + 250)},   {{200, 100}, 20000.0 / (20000 + 1400)},
      {{200, -100}, (-20000.0 + 1200) / -20000}, {{100, -50}, (-5000.0 + 500) / -5000},
      {{100, 0}, 0.0},                         {{0, 50}, 0.0}};
  std::size_t found = 0;
  for (const Element* cell : cells) {
    const double w = cell->number("data-u1"), tau = cell->number("data-u2");
    const auto it = expected.find({w, tau});
    if (it == expected.end()) continue;
    ++found;
    EXPECT_NEAR(cell->number("data-efficiency"), it->second, 1e-12) << w << ", " << tau;
    if (w == 100 && tau == 50) {
      // An interior node: its tile is centred on the node's pixel (w in rpm on the x axis).
      const double cx = cell->number("x") + cell->number("width") / 2;
      const double cy = cell->number("y") + cell->number("height") / 2;
      EXPECT_NEAR(axes.x(cx), 100 * 60 / (2 * std::numbers::pi), axes.half_pixel_x());
      EXPECT_NEAR(axes.y(cy), 50.0, axes.half_pixel_y());
    }
  }
  EXPECT_EQ(found, expected.size());
  // The tooltip of each cell says the efficiency in percent.
  bool tooltip = false;
  for (const Element& e : doc) tooltip = tooltip || (e.tag == "title" && e.text.find("95.2 %") != std::string::npos);
  EXPECT_TRUE(tooltip) << "a <title> with 95.2 % (5000/5250)";
  EXPECT_FALSE(select(doc, 0, "path", "contour").empty()) << "contour lines between the bands";
  EXPECT_EQ(select(doc, 0, "polyline", "limit").size(), 2u) << "+tau_max and -tau_max";
}

// "FILE:LINE:" of the first line of `file` holding `text`.
std::string where_in(const std::string& file, const std::string& text) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(text) != std::string::npos) return file + ":" + std::to_string(n) + ":";
  ADD_FAILURE() << "'" << text << "' not in " << file;
  return "";
}

void expect_plot_error(const std::string& model_file, const std::string& offending, const std::string& message) {
  const ScratchDirectory dir;
  const std::string model = test_model(model_file);
  const test::CliRun run =
      run_lever({"simulate", model, "-o", dir.file("run.csv"), "--plot", dir.file("plots.html")});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(where_in(model, offending)), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
  EXPECT_TRUE(dir.entries().empty()) << "no result and no plot from bad input";
}

TEST(Plots, UnknownVariableInSeriesIsAnInputErrorAtItsLine) {
  expect_plot_error("plots_bad_series.toml", "ramp.yy", "unknown variable 'ramp.yy'");
}

TEST(Plots, UnknownTableIsAnInputErrorAtItsLine) {
  expect_plot_error("plots_bad_table.toml", "ramp.loss", "unknown 2-D table 'ramp.loss'");
}

TEST(Plots, UnitOfTheWrongDimensionIsAnInputErrorAtItsLine) {
  expect_plot_error("plots_bad_unit.toml", "kWh", "unit 'kWh'");
}

TEST(Plots, UnknownPlotKindIsAnInputErrorAtItsLine) {
  expect_plot_error("plots_bad_kind.toml", "\"pie\"", "unknown kind 'pie'");
}

TEST(Plots, UnknownExtensionAndUnwritablePathAreInputErrors) {
  const ScratchDirectory dir;
  const test::CliRun pdf = run_lever({"simulate", test_model("plots_signals.toml"), "-o", dir.file("run.csv"),
                                      "--plot", dir.file("plots.pdf")});
  EXPECT_EQ(pdf.exit_code, 2);
  EXPECT_NE(pdf.err.find("plots.pdf"), std::string::npos) << pdf.err;
  EXPECT_NE(pdf.err.find(".html or .png"), std::string::npos) << pdf.err;
  const std::string nowhere = dir.file("missing/plots.html");
  const test::CliRun unwritable =
      run_lever({"simulate", test_model("plots_signals.toml"), "-o", dir.file("run.csv"), "--plot", nowhere});
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.err.find("cannot write '" + nowhere + "'"), std::string::npos) << unwritable.err;
}

TEST(Plots, ANetlistWithoutPlotsDrawsItsStatesAndTheSignalsAskedFor) {
  const ScratchDirectory dir;
  // rc_discharge: one state, the capacitor's voltage; --signals adds the resistor's current.
  const std::string html = plot_file(dir, test_model("rc_discharge.toml"), "rc.html", {"--signals", "resistor.i"});
  const std::vector<std::string> specs = script_texts(html, "chart-spec");
  ASSERT_EQ(specs.size(), 2u) << "one panel per unit: V, then A";
  EXPECT_NE(specs[0].find("\"label\":\"capacitor.v\",\"unit\":\"V\""), std::string::npos) << specs[0];
  EXPECT_NE(specs[1].find("\"label\":\"resistor.i\",\"unit\":\"A\""), std::string::npos) << specs[1];
}

TEST(Plots, VoltPlotsHaveTheIssuesFigures) {
  const ScratchDirectory dir;
  const std::string html =
      plot_file(dir, test::source_path("models/volt_ev.toml"), "volt.html", {"--stop-time", "60"});
  const std::vector<Element> doc = parse_markup(html);
  EXPECT_EQ(titles(doc), (std::vector<std::string>{"Speed against the cycle's target", "Battery power",
                                                   "SOC and pack temperature",
                                                   "MGA operating points over its efficiency map",
                                                   "MGB operating points over its efficiency map", "Energy split"}));
  EXPECT_EQ(plot_count(doc), 3) << "two maps and the bars; the rest are charts";
  // The maps are shaded from the motors' loss tables, and the energy split has one bar per entry.
  EXPECT_GT(select(doc, 0, "rect", "map-cell").size(), 100u);
  EXPECT_GT(select(doc, 1, "rect", "map-cell").size(), 100u);
  EXPECT_FALSE(select(doc, 1, "circle", "point").empty());
  std::size_t energy_entries = 0;
  std::istringstream netlist(read_file(test::source_path("models/volt_ev.toml")));
  for (std::string line; std::getline(netlist, line);) energy_entries += line.rfind("energy_MJ.", 0) == 0;
  EXPECT_EQ(select(doc, 2, "rect", "bar").size(), energy_entries);
  EXPECT_GE(energy_entries, 10u);
  // Speed in km/h: the target's fastest in the first minute is the cycle file's (m/s there).
  double fastest = 0;
  std::istringstream cycle(read_file(test::source_path("models/cycles/udds.csv")));
  std::string row;
  std::getline(cycle, row);  // cycSecs,cycMps,...
  while (std::getline(cycle, row))
    if (std::strtod(row.c_str(), nullptr) <= 60) fastest = std::max(fastest, std::strtod(row.c_str() + row.find(',') + 1, nullptr));
  const auto speed = chart_columns(html, 0);
  EXPECT_NEAR(*std::max_element(speed[2].begin(), speed[2].end()), 3.6 * fastest, 1e-4);
}

}  // namespace
}  // namespace lever
