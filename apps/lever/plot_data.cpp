#include "apps/lever/plot_data.hpp"

#include "apps/lever/plot_panels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace lever::cli {
namespace {

std::string in_brackets(const std::string& unit) { return unit.empty() ? "" : "[" + unit + "]"; }

// The label of a variable's SI unit: its declared unit when that is coherent SI, else the dimension.
std::string si_label(const Unit& declared, const std::string& written) {
  if (is_coherent_si(declared)) return written;
  return declared.dim.dimensionless() ? "" : declared.dim.to_string();
}

VarId find_variable(const PlotRef& ref, const Model& model, const std::string& what) {
  const VarId v = model.system.find(ref.text);
  if (v == kNoVar || v >= model.layout.observable.size() || !model.layout.observable[v])
    throw InputError(what + ": unknown variable '" + ref.text + "' (see `lever inspect --variables`)", ref.where);
  return v;
}

Unit read_display_unit(const PlotRef& ref, const std::string& what) {
  try {
    return parse_unit(ref.text);
  } catch (const InputError& e) {
    throw InputError(what + ": unit '" + ref.text + "': " + e.what(), ref.where);
  }
}

// Variables sharing one axis must share a dimension (where their units tell it); a display unit
// must have that dimension. A variable without a unit (a signal port) takes the axis's.
PlotAxis bind_axis(const std::vector<PlotRef>& refs, const std::optional<PlotRef>& unit, const Model& model,
                   const std::string& what) {
  PlotAxis axis;
  std::optional<Dimension> dimension;
  std::string first_with_unit;
  for (const PlotRef& ref : refs) {
    const VarId v = find_variable(ref, model, what);
    axis.variables.push_back(v);
    axis.names.push_back(ref.text);
    const std::string& written = model.system.variables[v].unit;
    if (written.empty()) continue;
    const Unit declared = parse_unit(written);
    if (dimension && declared.dim != *dimension)
      throw InputError(what + ": '" + ref.text + "' is in " + written + " but '" + first_with_unit + "' is in " +
                           axis.unit_label + ": one axis shows one dimension (put it on the right axis)",
                       ref.where);
    if (!dimension) {
      dimension = declared.dim;
      first_with_unit = ref.text;
      axis.unit_label = si_label(declared, written);
    }
  }
  if (unit) {
    axis.shown = read_display_unit(*unit, what);
    if (dimension && axis.shown.dim != *dimension)
      throw InputError(what + ": unit '" + unit->text + "' is " + axis.shown.dim.to_string() + " but '" +
                           first_with_unit + "' is " + dimension->to_string(),
                       unit->where);
    axis.unit_label = unit->text;
  }
  return axis;
}

template <typename Table>
const Table* find_table(const PlotRef& ref, const std::vector<std::string>& names,
                        const std::vector<std::unique_ptr<Table>>& tables, const std::string& what,
                        const char* kind) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == ref.text) return tables[k].get();
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError(what + ": unknown " + kind + " table '" + ref.text + "' (instance path and table name; " +
                       (known.empty() ? std::string("the model has none") : "the model has: " + known) + ")",
                   ref.where);
}

BoundPlot bind_plot(const PlotSpec& spec, const Model& model) {
  const std::string what = "plot '" + spec.key + "'";
  BoundPlot plot;
  plot.kind = spec.kind;
  plot.title = spec.title;
  switch (spec.kind) {
    case PlotKind::Lines:
      plot.left = bind_axis(spec.series, spec.unit, model, what);
      if (!spec.right.empty()) plot.right = bind_axis(spec.right, spec.right_unit, model, what);
      break;
    case PlotKind::OperatingPoints:
      plot.left = bind_axis({*spec.x}, spec.x_unit, model, what);
      plot.right = bind_axis({*spec.y}, spec.y_unit, model, what);
      if (spec.map) {
        plot.map = find_table(*spec.map, model.system.table2_names, model.system.tables2, what, "2-D");
        plot.map_name = spec.map->text;
      }
      if (spec.limit) plot.limit = find_table(*spec.limit, model.system.table_names, model.system.tables, what, "1-D");
      break;
    case PlotKind::Bars: {
      plot.summary_group = spec.summary->text;
      const std::string prefix = plot.summary_group + ".";
      for (std::size_t k = 0; k < model.summary.size(); ++k)
        if (model.summary[k].name.rfind(prefix, 0) == 0) plot.summary_entries.push_back(k);
      if (plot.summary_entries.empty())
        throw InputError(what + ": the [summary] has no entries " + prefix + "*", spec.summary->where);
      break;
    }
  }
  return plot;
}

double shown(double si, const Unit& unit) { return (si - unit.offset) / unit.scale; }

std::vector<double> column_of(VarId v, const Unit& unit, const Results& results, const std::vector<VarId>& columns) {
  const std::size_t column = std::find(columns.begin(), columns.end(), v) - columns.begin();
  std::vector<double> out(results.rows());
  for (std::size_t k = 0; k < results.rows(); ++k) out[k] = shown(results.at(k, column), unit);
  return out;
}

std::vector<Curve> curves(const PlotAxis& axis, const Results& results, const std::vector<VarId>& columns) {
  std::vector<Curve> out;
  for (std::size_t k = 0; k < axis.variables.size(); ++k)
    out.push_back(Curve{axis.names[k], results.time, column_of(axis.variables[k], axis.shown, results, columns),
                        is_reference_name(axis.names[k])});
  return out;
}

// An axis of one series is named by it; of several, by their unit alone.
std::string axis_name(const PlotAxis& axis) { return axis.names.size() == 1 ? axis.names[0] : ""; }

// Efficiency of the power x*y through a machine losing `loss`: out over in, motoring (x*y > 0)
// x*y / (x*y + loss), generating (x*y < 0) (x*y + loss) / (x*y). At rest or without torque
// nothing useful comes out of the loss: 0 (the limit of both), undefined only if nothing is lost.
double efficiency(double u1, double u2, double loss) {
  const double power = u1 * u2;
  if (!std::isfinite(loss) || (power == 0 && loss == 0)) return std::numeric_limits<double>::quiet_NaN();
  if (power == 0) return 0.0;
  const double eta = power > 0 ? power / (power + loss) : (power + loss) / power;
  return std::clamp(eta, 0.0, 1.0);
}

EfficiencyMap efficiency_map(const BoundPlot& plot) {
  const Table2D& table = *plot.map;
  EfficiencyMap map;
  map.name = plot.map_name;
  map.u1 = table.u1s();
  map.u2 = table.u2s();
  for (double u : map.u1) map.x.push_back(shown(u, plot.left.shown));
  for (double u : map.u2) map.y.push_back(shown(u, plot.right.shown));
  for (std::size_t i = 0; i < map.u1.size(); ++i)
    for (std::size_t j = 0; j < map.u2.size(); ++j) {
      const double loss = table.z(i, j);
      double eta = efficiency(map.u1[i], map.u2[j], loss);
      // Beyond the torque limit the map is an extrapolation nobody drives: leave it unshaded.
      if (plot.limit && std::abs(map.u2[j]) > plot.limit->value(std::abs(map.u1[i])) * (1 + 1e-9))
        eta = std::numeric_limits<double>::quiet_NaN();
      map.loss.push_back(loss);
      map.efficiency.push_back(eta);
    }
  return map;
}

// +limit(|x|) and -limit(|x|) across the map's speeds (or the limit table's own): at both ends
// and at every breakpoint between.
std::vector<Curve> limit_curves(const BoundPlot& plot) {
  Curve upper{"torque limit", {}, {}}, lower{"", {}, {}};
  const Table1D& limit = *plot.limit;
  const double lo = plot.map ? plot.map->u1s().front() : limit.xs().front();
  const double hi = plot.map ? plot.map->u1s().back() : limit.xs().back();
  std::vector<double> speeds{lo};
  for (double u : limit.xs())
    if (u > lo && u < hi) speeds.push_back(u);
  speeds.push_back(hi);
  for (double u : speeds) {
    const double x = shown(u, plot.left.shown), tau = limit.value(std::abs(u));
    upper.x.push_back(x);
    upper.y.push_back(shown(tau, plot.right.shown));
    lower.x.push_back(x);
    lower.y.push_back(shown(-tau, plot.right.shown));
  }
  return {upper, lower};
}

std::string labelled(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " " + in_brackets(unit);
}

}  // namespace

std::vector<BoundPlot> bind_plots(const std::vector<PlotSpec>& specs, const Model& model) {
  std::vector<BoundPlot> out;
  for (const PlotSpec& spec : specs) out.push_back(bind_plot(spec, model));
  return out;
}

std::vector<VarId> plot_variables(const std::vector<BoundPlot>& plots) {
  std::vector<VarId> out;
  for (const BoundPlot& plot : plots)
    for (const PlotAxis* axis : {&plot.left, &plot.right})
      for (VarId v : axis->variables)
        if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  return out;
}

std::vector<Figure> build_figures(const std::vector<BoundPlot>& plots, const Results& results,
                                  const std::vector<VarId>& columns, const std::vector<SummaryEntry>& summary,
                                  const std::vector<double>& summary_values) {
  std::vector<Figure> out;
  for (const BoundPlot& plot : plots) {
    switch (plot.kind) {
      case PlotKind::Lines: {
        LineFigure f;
        f.title = plot.title;
        f.y_label = axis_name(plot.left);
        f.y_unit = plot.left.unit_label;
        f.right_label = axis_name(plot.right);
        f.right_unit = plot.right.unit_label;
        f.left = curves(plot.left, results, columns);
        f.right = curves(plot.right, results, columns);
        out.emplace_back(std::move(f));
        break;
      }
      case PlotKind::OperatingPoints: {
        MapFigure f;
        f.title = plot.title;
        f.x_label = labelled(plot.left.names[0], plot.left.unit_label);
        f.y_label = labelled(plot.right.names[0], plot.right.unit_label);
        f.points = Curve{"operating points (" + plot.left.names[0] + ", " + plot.right.names[0] + ")",
                         column_of(plot.left.variables[0], plot.left.shown, results, columns),
                         column_of(plot.right.variables[0], plot.right.shown, results, columns)};
        if (plot.map) f.map = efficiency_map(plot);
        if (plot.limit) f.limits = limit_curves(plot);
        out.emplace_back(std::move(f));
        break;
      }
      case PlotKind::Bars: {
        BarFigure f;
        f.title = plot.title;
        const std::string unit = summary[plot.summary_entries[0]].unit;
        bool same_unit = true;
        for (std::size_t k : plot.summary_entries) {
          f.names.push_back(summary[k].name.substr(plot.summary_group.size() + 1));
          f.values.push_back(summary_values[k]);
          same_unit = same_unit && summary[k].unit == unit;
        }
        f.value_label = labelled(plot.summary_group, same_unit ? unit : "");
        out.emplace_back(std::move(f));
        break;
      }
    }
  }
  return out;
}

}  // namespace lever::cli
