#!/usr/bin/env bash
# The sanitizer build: lever, its fast unit tests and the libFuzzer targets built with clang under
# AddressSanitizer and UndefinedBehaviorSanitizer (in build-asan/), the tests run, then each fuzz
# target for SECONDS (default 20) from a seed corpus made of the shipped models, components, maps,
# recordings and cycles. Any sanitizer report, crash, leak or uncaught exception fails it; a
# crashing input is kept in build-asan/fuzz-findings/. Used by ctest (test `sanitizers`) and by
# bench/fuzz.sh for the long runs.
#   scripts/sanitize.sh [SECONDS]      SECONDS=0: build and run the unit tests only
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
build=build-asan
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags" \
      -DLEVER_FUZZ=ON -DLEVER_BENCH=OFF "${launcher[@]}" >/dev/null
targets=(expression units netlist library recording map log)
cmake --build "$build" -j "${LEVER_JOBS:-$(nproc)}" --target lever lever_tests "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The fast tests: parsing, units, tables, expressions, structure, the bad-input and never-crash
# cases (which run the sanitized lever binary), outputs and recordings; not the cycle runs.
fast='AliasReduction.*:Analytic*:BadInput.*:Events.*:Expr*:Matching.*:MaximumMatching.*:Augment.*'
fast+=':StronglyConnectedComponents.*:StructuralDefect.*:Pantelides.*:LogImport*:LowerTest.*:Lowpass.*'
fast+=':NetlistReading.*:NeverCrash.*:NeverLie.*:ExitCodes.*:Outputs*:Parser*:Recording*:Results*:SolverFailure.*'
fast+=':Summary*:Table1D*:Table2D*:Tape.*:Units.*:Variants.Override*:Docs.*'
"$build/lever_tests" --gtest_filter="$fast" --gtest_brief=1
((seconds > 0)) || exit 0

# Seeds: the files lever reads, and the equations of the component library one per file.
corpus="$build/fuzz-corpus"
findings="$build/fuzz-findings"
rm -rf "$corpus"
mkdir -p "$findings"
for t in "${targets[@]}"; do mkdir -p "$corpus/$t"; done
cp models/*.toml models/msl/*.toml tests/models/*.toml "$corpus/netlist/" 2>/dev/null || true
cp components/*.toml tests/models/*library*.toml "$corpus/library/" 2>/dev/null || true
cp models/maps/*.toml "$corpus/map/"
cp tests/models/*.csv models/cycles/*.csv "$corpus/recording/" 2>/dev/null || true
cp tests/models/*.csv "$corpus/log/" 2>/dev/null || true
n=0
grep -oh '"[^"]*=[^"]*"' components/*.toml | tr -d '"' | sort -u | while IFS= read -r equation; do
  n=$((n + 1)); printf '%s' "$equation" > "$corpus/expression/$n"
done
grep -oh '"[0-9.e+-]* *[A-Za-z%][A-Za-z0-9*/^().%-]*"' components/*.toml models/*.toml | tr -d '"' | sort -u |
  while IFS= read -r quantity; do n=$((n + 1)); printf '%s' "$quantity" > "$corpus/units/$n"; done

for t in "${targets[@]}"; do
  echo "fuzz_$t: $seconds s"
  "$build/fuzz_$t" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$findings/$t-" -print_final_stats=1 "$corpus/$t" 2>&1 |
    grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|^INFO: seed corpus|ERROR|SUMMARY|Test unit written" || true
  if ls "$findings/$t-"* >/dev/null 2>&1; then echo "fuzz_$t found a failing input: $(ls "$findings/$t-"*)"; exit 1; fi
done
