# Sourced by bench/i3_trips.sh and bench/i3_concealed_trips.sh.
# Heating + A/C energy a trip recorded [MJ]: the heater's voltage x current where the log has
# them (the dataset's README: in some summer files "Heating Power CAN" is stuck at a constant;
# TripA26's reads 118 W throughout while its heater draws 0 A), else that column, plus the A/C.
recorded_climate_MJ() {
  awk -F';' 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i ~ /^Heating Power CAN/) h = i; if ($i ~ /^AirCon Power/) a = i; if ($i ~ /^Time/) t = i;
                                                  if ($i ~ /^Heater Voltage/) hv = i; if ($i ~ /^Heater Current/) hi = i }; next }
             { p = (hv && hi ? $hv * $hi / 1000 : $h) + $a
               if (NR > 2) e += 0.5 * (prev + p) * ($t - prev_t); prev = p; prev_t = $t }
             END { printf "%.3f", e / 1000 }' "$1"
}
