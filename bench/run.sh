#!/bin/sh
# Builds lever_bench in Release, runs the scaling benchmark and prints the markdown tables that
# bench/README.md shows. Extra arguments go to the benchmark, e.g. --benchmark_filter=rc_ladder.
#   bench/run.sh                      build in /tmp/lever-bench-build (LEVER_BENCH_BUILD to change)
set -eu

source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${LEVER_BENCH_BUILD:-/tmp/lever-bench-build}

cmake -S "$source_dir" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
ninja -C "$build_dir" lever_bench

json="$build_dir/bench_scaling.json"
# Times in the tables are CPU times: on a shared machine wall time also counts waiting for a core.
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
# Three repetitions, medians reported: the largest sizes run one iteration per repetition.
"$build_dir/lever_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$json" --benchmark_out_format=json "$@"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$json" "$build_dir/scaling_table.md" <<'EOF'
import json, math, sys

runs = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
        continue
    kind, model, n = b["run_name"].split("/")
    runs[(kind, model, int(n))] = b

def exponent(kind, model, key):
    small, large = runs.get((kind, model, 1000)), runs.get((kind, model, 10000))
    if not (small and large):
        return "n/a"
    return "%.2f" % math.log10(large[key] / small[key])

lines = []
for model in sorted({m for k, m, _ in runs if k != "LinearSolverChoice"}):
    sizes = sorted(n for k, m, n in runs if k == "Simulate" and m == model)
    lines += ["### " + model, "",
              "| N | unknowns | Jacobian nonzeros | compile ms | simulate ms | steps | ms per step |",
              "|---:|---:|---:|---:|---:|---:|---:|"]
    for n in sizes:
        sim = runs[("Simulate", model, n)]
        comp = runs.get(("Compile", model, n), {"cpu_time": float("nan")})
        lines.append("| %d | %d | %d | %.1f | %.1f | %d | %.3f |" % (
            n, sim["unknowns"], sim["jac_nnz"], comp["cpu_time"], sim["cpu_time"], sim["steps"],
            sim["cpu_time"] / sim["steps"]))
    lines += ["", "Exponent from N = 1000 to 10000 (time ~ N^k): compile k = %s, simulate k = %s." % (
        exponent("Compile", model, "cpu_time"), exponent("Simulate", model, "cpu_time")), ""]
    phases = [n for k, m, n in runs if k == "CompilePhases" and m == model]
    if phases:
        lines += ["| N | read ms | flatten ms | analyze ms | compile ms |", "|---:|---:|---:|---:|---:|"]
        for n in sorted(phases):
            p = runs[("CompilePhases", model, n)]
            lines.append("| %d | %.1f | %.1f | %.1f | %.1f |" % (
                n, p["read_ms"], p["flatten_ms"], p["analyze_ms"], p["compile_ms"]))
        lines.append("")

choice = sorted(n for k, m, n in runs if k == "LinearSolverChoice" and m == "dense")
if choice:
    lines += ["### dense LU against KLU (RC ladder, one run of the netlist's horizon)", "",
              "| unknowns | dense ms | KLU ms |", "|---:|---:|---:|"]
    for n in choice:
        lines.append("| %d | %.3f | %.3f |" % (n, runs[("LinearSolverChoice", "dense", n)]["cpu_time"] / 1e3,
                                              runs[("LinearSolverChoice", "klu", n)]["cpu_time"] / 1e3))
    lines.append("")

table = "\n".join(lines)
open(sys.argv[2], "w").write(table)
print(table)
EOF
echo "tables written to $build_dir/scaling_table.md, raw results in $json"
