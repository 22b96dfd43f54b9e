// lever check-log: read recordings as lever diagnose reads them, before any model is involved,
// and say what was read (each channel, its log column and unit, how much of it is present) and
// which recording defects would be excluded. A quick look at a new log and its column map.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "apps/lever/commands.hpp"
#include "diagnose/log_import.hpp"
#include "diagnose/log_map.hpp"
#include "diagnose/recording_set.hpp"

namespace lever::cli {
namespace {

std::string percent_present(const std::vector<double>& values) {
  const auto present = std::count_if(values.begin(), values.end(), [](double x) { return std::isfinite(x); });
  char text[32];
  std::snprintf(text, sizeof text, "%5.1f %%", values.empty() ? 0.0 : 100.0 * double(present) / double(values.size()));
  return text;
}

void print_channels(const diagnose::Recording& rec, const std::vector<diagnose::RecordingColumn>& columns,
                    const std::string& heading) {
  for (const diagnose::RecordingColumn& c : columns) {
    const auto from = rec.mapped_from.find(c.name);
    const std::string source = from != rec.mapped_from.end() ? "'" + from->second.log_column + "'"
                                                             : "column " + std::to_string(c.header_column);
    std::printf("  %-8s %-24s %s present  <- %s in %s", heading.c_str(), c.name.c_str(),
                percent_present(c.values).c_str(), source.c_str(), c.unit_text.empty() ? "SI" : c.unit_text.c_str());
    if (c.lowpass_s > 0) std::printf(", compared low-passed at %g s", c.lowpass_s);
    std::printf("\n");
  }
}

}  // namespace

std::function<int()> add_check_log(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check-log", "Read recordings as diagnose does (through a column map when given); list their channels and "
                   "the recording defects it would exclude");
  auto logs = std::make_shared<std::vector<std::string>>();
  auto map_path = std::make_shared<std::string>();
  cmd->add_option("recordings", *logs, "recording or log files (.csv)")->required();
  cmd->add_option("--map", *map_path, "column map (.toml) reading each file as a foreign log (docs/diagnose.md)");
  return [logs, map_path]() {
    const std::optional<diagnose::LogMap> map =
        map_path->empty() ? std::nullopt : std::optional<diagnose::LogMap>(diagnose::read_log_map(*map_path));
    if (map) std::cerr << diagnose::unmapped_columns_note(*logs, *map);
    for (const std::string& log : *logs) {
      std::vector<diagnose::RecordingDefect> defects;
      const diagnose::Recording rec = diagnose::read_checked_recording(log, map ? &*map : nullptr, defects);
      std::printf("%s: %zu samples, %.1f-%.1f s\n", log.c_str(), rec.time.size(), rec.time.front(), rec.time.back());
      print_channels(rec, rec.columns, "channel");
      print_channels(rec, rec.context, "context");
      std::cout << diagnose::describe_defects(log, defects);
    }
    return 0;
  };
}

}  // namespace lever::cli
