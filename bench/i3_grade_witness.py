#!/usr/bin/env python3
"""What the i3 trips say about their road grade, outside lever (bench/README.md, "Diagnose on
real trips"): the map's elevation against the car's own witnesses of the grade.

  bench/i3_grade_witness.py ../shared/data/bmw_i3/TripA26.csv ../shared/data/bmw_i3/TripB30.csv

Per trip it prints
  - how much the elevation moves while the car stands (a map's, interpolated in time, does);
  - the accelerometer's mean beyond the recorded speed's derivative while moving, which is
    g*grade on average, beside the map's g*grade;
  - k, the share of the map's grade (over distance windows of L metres) in the accelerometer's
    slow residual (both low-passed at 10 s, as lever compares them): 1 where the map's profile is
    the road's;
  - k in the motor torque while driving in traction (the model's inertia and EPA road load
    taken off), beside a constant excess and a v^2 term.
Plain Python 3, no packages."""
import bisect
import math
import sys

from i3_log import column, read_log
from least_squares import least_squares

MASS, R_WHEEL, RATIO = 1417.5, 0.339, 9.665  # models/bmw_i3.toml
M_EFF = MASS + 3.26 / R_WHEEL**2 + 0.033 * RATIO**2 / R_WHEEL**2
G = 9.81


def load(path):
    header, rows = read_log(path)
    cols = [column(header, p) for p in ("Time", "Velocity", "Elevation", "Motor Torque", "Longitudinal Acceleration")]
    data = [[float(r[c]) if r[c] else float("nan") for c in cols] for r in rows]
    t, v, z, tau, ax = (list(x) for x in zip(*data))
    return t, [x / 3.6 for x in v], z, tau, ax


def lowpass(t, x, tau):  # forward then backward first-order, as diagnose/lowpass.cpp
    y = list(x)
    for order in (range(len(y)), range(len(y) - 1, -1, -1)):
        state, last = None, None
        for k in order:
            state = y[k] if state is None else state + (1 - math.exp(-abs(t[k] - last) / tau)) * (y[k] - state)
            last, y[k] = t[k], state
    return y


def report(path):
    t, v, z, tau, ax = load(path)
    n = len(t)
    s = [0.0]
    for k in range(1, n):
        s.append(s[-1] + 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1]))

    def z_at(x):
        j = min(max(bisect.bisect_left(s, x), 1), n - 1)
        return z[j] if s[j] == s[j - 1] else z[j - 1] + (x - s[j - 1]) / (s[j] - s[j - 1]) * (z[j] - z[j - 1])

    def grade(k, window):
        lo, hi = max(0.0, s[k] - window / 2), min(s[-1], s[k] + window / 2)
        return (z_at(hi) - z_at(lo)) / (hi - lo) if hi - lo > 1 else 0.0

    name = path.split("/")[-1]
    rest = sum(abs(z[k] - z[k - 1]) for k in range(1, n) if v[k] < 0.05 and v[k - 1] < 0.05)
    total = sum(abs(z[k] - z[k - 1]) for k in range(1, n))
    print(f"{name}: {s[-1] / 1000:.1f} km, elevation {z[0]:.0f} -> {z[-1]:.0f} m; it moves {rest:.1f} m of {total:.1f} m at rest")

    dv = [0.0] * n
    for k in range(1, n - 1):
        dv[k] = (v[k + 1] - v[k - 1]) / (t[k + 1] - t[k - 1])
    moving = [k for k in range(1, n - 1) if v[k] > 3]
    map_g = [G * (z[k + 1] - z[k - 1]) / (t[k + 1] - t[k - 1]) / v[k] for k in moving]
    print(f"  accelerometer - dv/dt while moving: {sum(ax[k] - dv[k] for k in moving) / len(moving):+.4f} m/s^2;"
          f" the map's g*grade: {sum(map_g) / len(map_g):+.4f}")

    slow = [a - b for a, b in zip(lowpass(t, ax, 10.0), lowpass(t, dv, 10.0))]
    rms = math.sqrt(sum(x * x for x in slow) / n)
    for window in (50, 200, 800):
        g = lowpass(t, [G * grade(k, window) for k in range(n)], 10.0)
        c0, k = least_squares([[1.0, x] for x in g], slow)
        print(f"  accelerometer's slow residual (rms {rms:.3f} m/s^2) on the map's grade over {window} m: k = {k:+.2f}")

    smooth = [sum(v[max(0, k - 5):k + 6]) / len(v[max(0, k - 5):k + 6]) for k in range(n)]
    for window in (200, 400):
        rows, y = [], []
        for k in range(5, n - 5):
            if smooth[k] < 3 or tau[k] < 3:
                continue  # traction while moving: no friction brake in play
            a = (smooth[k + 5] - smooth[k - 5]) / (t[k + 5] - t[k - 5])
            road = 101.9 + 3.443 * smooth[k] + 0.3619 * smooth[k] ** 2
            y.append(tau[k] - (M_EFF * a + road) * R_WHEEL / RATIO)
            rows.append([1.0, smooth[k] ** 2, MASS * G * grade(k, window) * R_WHEEL / RATIO])
        c0, c2, k = least_squares(rows, y)
        print(f"  motor torque in traction, the map's grade over {window} m: k = {k:+.2f} beside a constant {c0:+.1f} N*m")


for trip in sys.argv[1:]:
    report(trip)
