#!/usr/bin/env python3
"""A by-hand check of models/bmw_i3.toml on a real trip of the TU Munich i3 data set
("Battery and Heating Data in Real Driving Cycles", Steinstraeter, Buberger, Trifonov, IEEE
DataPort 2020, doi 10.21227/6jr9-5235). Not a CI test: the trips are not in the repository.

    python3 models/bmw_i3/trip_energy.py ../shared/data/bmw_i3/TripA26.csv /tmp/tripA26_cycle.csv

writes the trip's speed trace as a cycle CSV (cycSecs [s], cycMps [m/s], as DriveCycle reads it)
and prints what the log recorded: the pack energy -integral(V*I) dt (the log's current is negative
while discharging), the heating energy (Heating Power CAN, and the heater's V*I, which some files
hold where CAN is stuck) and the A/C energy, the distance, and the start values to --set.
"""
import csv
import sys


def column(header, prefix):
    return next(k for k, name in enumerate(header) if name.startswith(prefix))


def main(trip_file, cycle_file):
    with open(trip_file, encoding="latin-1") as f:  # the degree signs are Latin-1
        reader = csv.reader(f, delimiter=";")
        header = next(reader)
        rows = [[float(cell) if cell.strip() else float("nan") for cell in row] for row in reader if row]
    c = {name: column(header, name) for name in (
        "Time", "Velocity", "Battery Voltage", "Battery Current", "Heating Power CAN", "AirCon Power",
        "Heater Voltage", "Heater Current",
        "SoC", "Battery Temperature", "Ambient Temperature", "Elevation")}

    with open(cycle_file, "w") as f:
        f.write("cycSecs,cycMps\n")
        for row in rows:
            f.write(f"{row[c['Time']]:.2f},{row[c['Velocity']] / 3.6:.6f}\n")

    pack = heating = heater_vi = aircon = distance = 0.0
    for row, after in zip(rows, rows[1:]):  # rectangles: the log is 10 Hz without gaps
        dt = after[c["Time"]] - row[c["Time"]]
        pack += -row[c["Battery Voltage"]] * row[c["Battery Current"]] * dt
        heating += row[c["Heating Power CAN"]] * 1e3 * dt
        heater_vi += row[c["Heater Voltage"]] * row[c["Heater Current"]] * dt
        aircon += row[c["AirCon Power"]] * 1e3 * dt
        distance += row[c["Velocity"]] / 3.6 * dt
    first, last = rows[0], rows[-1]
    print(f"duration {last[c['Time']]:.1f} s, distance {distance / 1e3:.3f} km, "
          f"elevation {first[c['Elevation']]:.0f} -> {last[c['Elevation']]:.0f} m")
    print(f"pack energy {pack / 1e6:.4f} MJ ({pack / 3.6 / distance:.1f} Wh/km), heating {heating / 1e6:.4f} MJ "
          f"(heater V*I {heater_vi / 1e6:.4f} MJ), A/C {aircon / 1e6:.4f} MJ, pack minus heating and A/C {(pack - heating - aircon) / 1e6:.4f} MJ")
    print(f"start: --set battery.SOC_start={first[c['SoC']] / 100:.3f} --set 'battery.T_start={first[c['Battery Temperature']]:g} C'"
          f" --set 'battery.T_amb={first[c['Ambient Temperature']]:g} C'")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
