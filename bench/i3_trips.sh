#!/usr/bin/env bash
# lever diagnose on the two real BMW i3 trips of the TU Munich dataset (issue 7's proof; the
# trips are not in the repository: ../shared/data/bmw_i3/, or DATA=dir). Each trip is fitted with
# the other held out, through the shipped column map, which gives lever no heating or A/C channel.
# Then both trips are fitted together (no held-out trip): the summer trip is what tells a heater
# from a constant load. Prints the verdicts with their energies beside the heating + A/C energy
# the trips recorded.
#
#   bench/i3_trips.sh [OUT]        # OUT defaults to /tmp/i3_trips
set -euo pipefail
cd "$(dirname "$0")/.."
data=${DATA:-../shared/data/bmw_i3}
lever=${LEVER:-build/lever}  # a copy of the binary lets a rebuild go on meanwhile
out=${1:-/tmp/i3_trips}
mkdir -p "$out"

source bench/i3_recorded_climate.sh

for fit in TripB30 TripA26; do
  held=$([ "$fit" = TripB30 ] && echo TripA26 || echo TripB30)
  echo "== fitted on $fit, held out $held"
  echo "recorded heating + A/C: $fit $(recorded_climate_MJ "$data/$fit.csv") MJ, $held $(recorded_climate_MJ "$data/$held.csv") MJ"
  /usr/bin/time -f "diagnose: %e s wall, %U s CPU, %M KB" "$lever" diagnose models/bmw_i3.toml --map models/maps/bmw_i3_log.toml \
    --recording "$data/$fit.csv" --holdout "$data/$held.csv" --report "$out/$fit" 2>&1 |
    grep -E "^verdict|^  The model|^then|as refitted|^after|held out|^  battery energy error|diagnose:|^  fail|^  PASS" | head -40
done

echo "== fitted on both, none held out"
echo "recorded heating + A/C: TripB30 $(recorded_climate_MJ "$data/TripB30.csv") MJ, TripA26 $(recorded_climate_MJ "$data/TripA26.csv") MJ"
/usr/bin/time -f "diagnose: %e s wall, %U s CPU, %M KB" "$lever" diagnose models/bmw_i3.toml --map models/maps/bmw_i3_log.toml \
  --recording "$data/TripB30.csv" --recording "$data/TripA26.csv" --report "$out/both" 2>&1 |
  grep -E "^verdict|^  The model|^then|as refitted|^after|diagnose:|^  fail|^  PASS" | head -40
