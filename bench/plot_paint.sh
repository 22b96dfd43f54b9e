#!/usr/bin/env bash
# First paint of the two pages issue 27 names, in headless chromium (bench/plot_paint.mjs):
#  - the Volt on the UDDS, every MGA, MGB, battery and vehicle (body, wheel, axle) signal on a 1 s grid;
#  - a diagnose report of three 10 Hz recordings the UDDS's length (1369 s, five signals each, the
#    third held out), written from a hand-made Diagnosis by lever_sample_report (the report's own code).
#  - two series of 100,001 samples each (tests/models/plots_signals.toml at 0.1 ms);
#  - the same Volt run with the netlist's [plots] (simulate --plot), and, when LEVER_BASELINE names a lever of
#    the SVG era (before the charts), that lever's page of the same [plots], as the baseline of this session.
# Usage: bench/plot_paint.sh [BUILD_DIR]   (default build; needs lever and lever_sample_report built)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/lever" simulate models/volt_ev.toml --cycle udds --interval 1 -o "$out/udds.csv" >/dev/null
"$build/lever" plot "$out/udds.csv" --netlist models/volt_ev.toml --signals 'mga.*,mgb.*,battery.*,body.*,wheel.*,axle.*' \
  -o "$out/volt_udds.html"
"$build/lever_sample_report" "$out/report_3x10Hz.html" 3 1369 10
"$build/lever" simulate models/volt_ev.toml --cycle udds --interval 1 -o "$out/p.csv" --plot "$out/volt_plots.html" >/dev/null
# 100,001 samples per series: the ramp and the sine of tests/models/plots_signals.toml at 0.1 ms.
"$build/lever" simulate tests/models/plots_signals.toml --interval 1e-4 -o "$out/s.csv" --plot "$out/signals_100k.html" >/dev/null
pages=("$out/volt_udds.html" "$out/report_3x10Hz.html" "$out/volt_plots.html" "$out/signals_100k.html")
if [[ -n "${LEVER_BASELINE:-}" ]]; then
  "$LEVER_BASELINE" simulate models/volt_ev.toml --cycle udds --interval 1 -o "$out/b.csv" --plot "$out/volt_plots_baseline.html" >/dev/null
  pages+=("$out/volt_plots_baseline.html")
fi
uptime
node bench/plot_paint.mjs --runs 5 "${pages[@]}"
