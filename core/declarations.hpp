// What library files and netlists declare, as read from TOML, with source positions.
// Nothing here is evaluated yet: values stay as written (number or text) until flattening.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"

namespace lever {

// A value as written: a number, a text ("0.1 kg*m^2", "2*R", "data.csv"), or a boolean.
struct WrittenValue {
  std::variant<double, std::string, bool> value;
  SourceLoc where;
  std::string base_dir;  // directory of the file it was written in (relative paths resolve here)
};

// Modelica's min and max of a declaration, as written (numbers or expressions over parameters):
// a parameter outside them is bad input, a variable leaving them during a run stops it.
struct ValueRange {
  std::optional<WrittenValue> min, max;
};

struct ParameterDecl {
  std::string name;
  std::optional<WrittenValue> default_value;  // none: must be set by the instance
  std::string unit;                           // declared unit (coherent SI), "" = dimensionless
  bool is_string = false;                     // text parameter (file names, column names)
  std::string doc;
  SourceLoc where;
  ValueRange range;
};

struct EquationDecl {
  std::string text;
  SourceLoc where;
};

struct PortDecl {
  std::string name;
  std::string domain;  // electrical, rotational, translational, thermal, input, output
  SourceLoc where;
  // An optional physical port (MSL's useSupport, useHeatPort): the equation that holds in place of
  // `through = 0` while nothing is connected to it ("support.w = 0", "heatPort.T = T"); "" for none.
  EquationDecl when_unconnected;
  std::string doc;
};

struct VariableDecl {
  std::string name;
  std::optional<WrittenValue> start;
  bool fixed = false;
  bool discrete = false;  // changes only at events; its start is its initial value
  bool prefer_state = false;  // keep as a state when index reduction must choose (Modelica StateSelect.prefer)
  bool constraint = false;    // a constraint force (tooth force, locked torque): listed by inspect --constraints
  std::string unit;
  std::string doc;
  SourceLoc where;
  ValueRange range;
};

// table1(NAME, x) in equations reads a 1-D table declared by its component type, table2(NAME, u1, u2)
// a 2-D one (declared with format = "grid" for a grid CSV file, or inline u1, u2 and z).
struct TableDecl {
  std::string name;
  std::string doc;
  bool two_dimensional = false;
  std::optional<WrittenValue> file;  // CSV file; text may use ${param} for string parameters
  std::string x_column, y_column;    // 1-D; may use ${param}
  std::vector<double> x, y;          // 1-D inline data (when no file)
  std::vector<double> u1, u2;        // 2-D inline breakpoints (rows, columns)
  std::vector<std::vector<double>> z;  // 2-D inline values: len(u1) rows of len(u2)
  std::string interpolation = "linear";  // 1-D: linear | smooth, may use ${param}
  std::string extrapolation = "hold";    // hold | linear
  std::string base_dir;
  SourceLoc where;
};

// Initial value given for a variable of an instance: { start = ..., fixed = true }.
struct StartOverride {
  std::optional<WrittenValue> start;
  std::optional<bool> fixed;
  SourceLoc where;
};

struct InstanceDecl {
  std::string name;
  std::string type;
  SourceLoc type_where;  // the type value itself
  std::map<std::string, WrittenValue> parameters;  // parameter overrides
  std::map<std::string, StartOverride> starts;     // variable initial values (by variable name)
  std::map<std::string, TableDecl> tables;         // replacements of the type's tables, by name
  SourceLoc where;
};

struct PortRefDecl {
  std::string path;  // "inst.port" or, inside a composite type, "port" for the type's own port
  SourceLoc where;
};

struct ConnectionDecl {
  std::string name;  // net name if given, else ""
  std::vector<PortRefDecl> ends;
  SourceLoc where;
};

struct ComponentType {
  std::string name;
  std::string doc;
  bool partial = false;              // only to be extended, never instantiated (MSL's `partial model`)
  std::vector<std::string> extends;  // the partials it extends, directly or through another, in order
  std::vector<ParameterDecl> parameters;
  std::vector<PortDecl> ports;
  std::vector<VariableDecl> variables;
  std::vector<EquationDecl> equations;
  std::vector<TableDecl> tables;
  // A composite type is a sub-netlist: its components and their connections.
  std::vector<InstanceDecl> components;
  std::vector<ConnectionDecl> connections;
  std::string file;
  std::string base_dir;
  SourceLoc where;

  const ParameterDecl* find_parameter(const std::string& n) const;
  const PortDecl* find_port(const std::string& n) const;
  const VariableDecl* find_variable(const std::string& n) const;
};

struct Settings {
  double start_time = 0.0;
  double stop_time = 1.0;
  double interval = 0.0;  // 0: (stop - start) / 500
  double rtol = 1e-6;
  double atol = 0.0;      // 0: rtol * nominal scale of each variable
  double max_step = 0.0;  // 0: no limit; else the largest step IDA may take [s]
};

// One entry of a netlist's [summary]: a named scalar result of a run (core/summary.hpp).
enum class SummaryKind { Integral, Share, Initial, Final, MaxAbs, Rms };

struct SummaryDecl {
  std::string name;
  SummaryKind kind = SummaryKind::Integral;
  std::string expression;    // equation language over flat variable names
  SourceLoc expression_where;  // the opening quote of the expression
  std::string unit;          // unit to report in; "" = the result's SI unit
  SourceLoc unit_where;
  std::string doc;
  SourceLoc where;           // the entry's key
};

// What one variant netlist ([model] base = "...") changed in its base, for `lever check`.
struct VariantEdit {
  std::string file;                       // the variant
  std::string base;                       // its base, as written
  SourceLoc remove_where;                 // its [model] remove list
  std::vector<std::string> removed, replaced, changed, added;  // instance names
  std::vector<std::string> dropped_nets;  // left with fewer than two ends by the removal
  std::map<std::string, std::vector<std::string>> cut_off;  // surviving instance -> removed ones it was wired to
  std::vector<std::string> dropped_summary;  // summary entries that named a removed instance
};

struct Netlist {
  std::string file;
  std::string base_dir;
  std::string name;
  std::vector<std::string> library_files;  // extra library files (absolute paths)
  Settings settings;
  std::vector<InstanceDecl> components;
  std::vector<ConnectionDecl> connections;
  std::vector<SummaryDecl> summary;  // in the order written
  std::vector<VariantEdit> variant_of;  // a variant's edits, its own first, then its base's; empty: not a variant
};

}  // namespace lever
