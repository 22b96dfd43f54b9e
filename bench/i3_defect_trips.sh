#!/usr/bin/env bash
# Recording defects put into the real BMW i3 trips (bench/i3_defect.py), and what lever check-log
# finds in each: every kind of defect docs/diagnose.md names, in the channels diagnose compares,
# on both trips, and the trips as recorded (which must give none). Under a minute; needs
# ../shared/data/bmw_i3 (or DATA=dir) and a built build/lever.
#
#   bench/i3_defect_trips.sh [OUT]        # OUT defaults to /tmp/i3_defects
set -euo pipefail
cd "$(dirname "$0")/.."
data=${DATA:-../shared/data/bmw_i3}
out=${1:-/tmp/i3_defects}
mkdir -p "$out"
map=models/maps/bmw_i3_log.toml

# trip, what bench/i3_defect.py puts in (times while driving, the trip's own)
cases="TripB30 --interpolate=all:300:320
TripB30 --interpolate=Velocity:700:720
TripB30 --interpolate=Battery Current:450:470
TripB30 --stuck=Battery Current:400:430
TripB30 --stuck=Battery Voltage:500:560
TripB30 --stuck=Motor Torque:250:270
TripB30 --stuck=Longitudinal Acceleration:600:640
TripB30 --spike=Battery Current:500:150
TripB30 --spike=Battery Voltage:550:-15
TripB30 --spike=Velocity:350:20
TripB30 --spike=Longitudinal Acceleration:450:40
TripB30 --gap=600:630
TripA26 --interpolate=all:950:970
TripA26 --interpolate=Battery Voltage:650:660
TripA26 --stuck=Battery Current:1000:1030
TripA26 --stuck=Velocity:1500:1515
TripA26 --spike=Motor Torque:900:-120
TripA26 --spike=Battery Current:1150:-80
TripA26 --gap=700:702"

for trip in TripB30 TripA26; do
  echo "== $trip as recorded"
  build/lever check-log --map "$map" "$data/$trip.csv" 2>/dev/null | grep -v "^  channel\|^  context\|samples, "
done
n=0
while IFS=' ' read -r trip defect; do
  n=$((n + 1))
  file="$out/case$n.csv"
  echo "== $(python3 bench/i3_defect.py "$data/$trip.csv" "$file" "$defect" | sed "s| -> .*||; s|^$data/||")"
  build/lever check-log --map "$map" "$file" 2>/dev/null | grep -v "^  channel\|^  context\|samples, " | sed "s|^$out/||"
done <<< "$cases"
