#!/usr/bin/env python3
"""What an i3 trip draws at standstill beyond its heating and A/C columns, outside lever
(bench/README.md, "Effects concealed in the real trips"): the car's other loads (12 V side,
blower, pumps) seen where the drive draws nothing.

  bench/i3_standstill_draw.py ../shared/data/bmw_i3/TripA26.csv ../shared/data/bmw_i3/TripB30.csv

Per trip and per 120 s of its time it prints the pack's power out (-V*I), the heater's V*I, the
A/C's power and what is left ("other"), averaged over the samples where the car stands
(speed < 0.3 km/h) with the motor idle (|torque| < 2 N*m); stretches with under 5 s of standstill
are skipped. Plain Python 3, no packages."""
import sys

from i3_log import column, read_log

BIN_S = 120.0
MIN_SAMPLES = 50  # 5 s at 10 Hz


def standstill_draw(path):
    header, rows = read_log(path)
    names = ("Time", "Velocity", "Motor Torque", "Battery Voltage", "Battery Current", "AirCon Power")
    t, v, tau, volt, amp, ac = (column(header, n) for n in names)
    hv = hi = None
    if any(h.startswith("Heater Voltage") for h in header):
        hv, hi = column(header, "Heater Voltage"), column(header, "Heater Current")
    bins = {}
    for r in rows:
        try:
            if float(r[v]) >= 0.3 or abs(float(r[tau])) >= 2.0:
                continue
            pack = -float(r[volt]) * float(r[amp])
            heater = float(r[hv]) * float(r[hi]) if hv is not None else 0.0
            aircon = 1000.0 * float(r[ac])
        except ValueError:  # an empty cell: no sample of that channel
            continue
        s = bins.setdefault(int(float(r[t]) // BIN_S), [0, 0.0, 0.0, 0.0])
        s[0] += 1
        s[1] += pack
        s[2] += heater
        s[3] += aircon
    return bins


def main(paths):
    if not paths:
        raise SystemExit(__doc__)
    for path in paths:
        print(path)
        print("   from     to  samples  pack [W]  heater [W]  A/C [W]  other [W]")
        for b, (n, pack, heater, aircon) in sorted(standstill_draw(path).items()):
            if n < MIN_SAMPLES:
                continue
            print("%7.0f %6.0f %8d %9.0f %11.0f %8.0f %10.0f" % (b * BIN_S, (b + 1) * BIN_S, n, pack / n, heater / n,
                                                                   aircon / n, (pack - heater - aircon) / n))


if __name__ == "__main__":
    main(sys.argv[1:])
