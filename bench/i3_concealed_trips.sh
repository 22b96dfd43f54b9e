#!/usr/bin/env bash
# lever diagnose on the real BMW i3 trips with a known effect concealed in them (bench/i3_conceal.py
# writes the log the car would have written with it): hills of +-15 m and +-5 m over a 2 km
# wavelength, a 150 kg payload and an electrical load of 800, 400 or 250 W (an air conditioning);
# and the winter trip made milder (its heater drawing half) and shorter (its first 450 s), which
# leave a heater less evidence; and hills beside a load. Each concealed trip is fitted with the
# other trip, as recorded, held out; or, to ask what the winter heater predicts on a cooler summer
# day, the other trip with its ambient temperature shifted. Needs ../shared/data/bmw_i3 (or
# DATA=dir); JOBS=2 runs two at a time.
#
#   bench/i3_concealed_trips.sh [OUT]        # OUT defaults to /tmp/i3_concealed; about 82 min CPU
#   ONLY='B30_held_.*' bench/i3_concealed_trips.sh   # the cases whose name matches
set -euo pipefail
cd "$(dirname "$0")/.."
data=${DATA:-../shared/data/bmw_i3}
lever=${LEVER:-build/lever}  # a copy of the binary lets a rebuild go on meanwhile
out=${1:-/tmp/i3_concealed}
jobs=${JOBS:-1}
mkdir -p "$out"
source bench/i3_recorded_climate.sh

# name, trip, held-out trip, what bench/i3_conceal.py adds (none, one option or more); a held-out
# trip written TRIP:OPTION,... is that trip as bench/i3_conceal.py writes it with those options
cases="A26_hills15 TripA26 TripB30 --hills=15
B30_hills15 TripB30 TripA26 --hills=15
A26_hills5 TripA26 TripB30 --hills=5
B30_payload150 TripB30 TripA26 --payload=150
A26_payload150 TripA26 TripB30 --payload=150
A26_load800 TripA26 TripB30 --load=800
A26_load400 TripA26 TripB30 --load=400
A26_load250 TripA26 TripB30 --load=250
B30_heater_half TripB30 TripA26 --heater-scale=0.5
B30_first450s TripB30 TripA26 --until=450
A26_hills15_load800 TripA26 TripB30 --hills=15 --load=800
B30_hills15_heater_half TripB30 TripA26 --hills=15 --heater-scale=0.5
B30_held_A26_3K_cooler TripB30 TripA26:--ambient-shift=-3
B30_held_A26_6K_cooler TripB30 TripA26:--ambient-shift=-6"

cases=$(grep -E "^(${ONLY:-.*}) " <<< "$cases")

run_case() {
  local name=$1 trip=$2 held=$3
  shift 3
  python3 bench/i3_conceal.py "$data/$trip.csv" "$out/$name.csv" "$@" > "$out/$name.conceal.txt"
  local held_log="$data/$held.csv"
  if [[ $held == *:* ]]; then
    held_log="$out/$name.held.csv"
    python3 bench/i3_conceal.py "$data/${held%%:*}.csv" "$held_log" $(tr , ' ' <<< "${held#*:}") >> "$out/$name.conceal.txt"
  fi
  /usr/bin/time -f "diagnose: %e s wall, %U s CPU, %M KB" "$lever" diagnose models/bmw_i3.toml \
    --map models/maps/bmw_i3_log.toml --recording "$out/$name.csv" --holdout "$held_log" \
    --report "$out/$name" > "$out/$name.log" 2>&1
  {
    echo "== $name: $(cat "$out/$name.conceal.txt"); held out $held"
    echo "recorded heating + A/C: $(recorded_climate_MJ "$out/$name.csv") MJ (the concealed load's own is not in it)"
    grep -E "^verdict|^  The |^then|as refitted|^after|^  held out|diagnose:|^  PASS|^  fail +(grade_profile|payload|mass_error|constant_load|ambient_load)" "$out/$name.log"
  } > "$out/$name.summary.txt"
}
export -f run_case recorded_climate_MJ
export data out lever

echo "$cases" | xargs -P "$jobs" -L 1 bash -c 'run_case "$@"' _
for name in $(echo "$cases" | cut -d' ' -f1); do cat "$out/$name.summary.txt"; done
