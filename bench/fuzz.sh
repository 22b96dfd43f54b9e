#!/usr/bin/env bash
# The long fuzz run (issue 24): every libFuzzer target of fuzz/ for SECONDS each (default 3600),
# sanitized, seeded as in CI. Prints each target's executions and coverage (libFuzzer's "cov:" and
# "ft:" at the end); a crash, a hang (> 10 s on one input), a sanitizer report or an uncaught
# exception stops it with the input in build-asan/fuzz-findings/.
#   bench/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
exec scripts/sanitize.sh "${1:-3600}"
