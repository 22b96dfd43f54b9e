#!/usr/bin/env python3
"""Conceal a known effect in a real BMW i3 trip: the log the car would have written with it.

    bench/i3_conceal.py TRIP.csv OUT.csv [--payload KG] [--hills METRES [--wavelength METRES]] [--load WATTS]
                        [--heater-scale K] [--until SECONDS] [--ambient-shift KELVIN]

--payload KG: the car carries KG more. The extra mass needs the extra force KG*(f + g*Crr) while
  the car moves, f being what the car's own accelerometer reads (the specific force
  der(v) + g*sin(grade): the road's true grade is in it, not the map's) and Crr the EPA road
  load's rolling share (A over the test weight's weight).
--hills METRES: the road rises and falls by METRES either side of the recorded elevation, a sine
  over the distance driven (--wavelength, default 2000 m). The recorded elevation and the
  accelerometer carry the hills, and the car's weight (the model's test weight plus any payload)
  pulls along their slope.

--load WATTS: an electrical load of WATTS drawn from the pack all along, moving or not (an air
  conditioning the log's own climate columns do not show).
--heater-scale K: the heater draws K times what it recorded (Heater Voltage x Heater Current), and
  its columns say so: 0.5 is a milder winter day, whose heating the model must still find.
--until SECONDS: the trip ends there (a shorter trip, with less evidence).
--ambient-shift KELVIN: the ambient temperature columns read KELVIN more: the same trip on a day
  that much warmer (or, negative, cooler) on which the climate drew what it recorded. Made a
  held-out trip, it asks what a load fitted at another temperature predicts there.

Either force reaches the logged motor torque through the wheel radius and the reduction; the
motor's electrical power grows by the extra shaft power over an efficiency (divided by it in
traction, times it in regeneration), and the logged current, voltage and SoC move with it. At
rest the brakes hold the car and nothing changes. The voltage drops as the trip's own pack
responds to current (pack_response: a fast resistance and a slow polarisation, regressed from
the trip's voltage) and by what the extra charge drawn takes off the open-circuit voltage (the
model's cell table at 25 C, 96 cells). A round resistance and no open-circuit term made the
voltage of a trip with a load concealed testify against the load. Every other column, and the file's format
(';', Latin-1), is kept.

What it tests: effects lever must find in a real trip's own noise, drive line and road, where the
generated logs of tests/test_diagnose_logs.cpp have only the model's. The constants are the
public specifications in models/bmw_i3.toml; the motor's efficiency is a round figure (its error
moves the electrical channels by a few per cent of the effect's own share). The open-circuit
voltage table is read from models/bmw_i3/battery/.
Plain Python, no numpy.
"""
import argparse
import bisect
import math
import os

from i3_log import column, read_log, write_log
from least_squares import least_squares

G = 9.80665
MASS = 1417.5             # kg, the model's EPA test weight
R_WHEEL = 0.339           # m, models/bmw_i3.toml
RATIO = 9.665             # single-speed reduction
CRR = 101.9 / (MASS * G)  # EPA target A over the test weight's weight
ETA_MOTOR = 0.90          # motor and inverter, a round figure
SLOW_S = 60.0             # s, the time constant of the pack's slow polarisation (pack_response)
Q_PACK_AS = 60.0 * 3600.0  # 60 Ah
CELLS = 96
OCV_TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "models", "bmw_i3", "battery",
                         "i3_cell_ocv.csv")
SMOOTH_S = 1.0            # the accelerometer's scatter averaged over this (centred)


def decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


def shifted(text, delta, at_least=0):
    """The number in `text` moved by delta, written with its own decimals; empty stays empty."""
    if not text:
        return text
    return f"{float(text) + delta:.{max(at_least, decimals(text))}f}"


def scaled(text, factor):
    """The number in `text` times factor, with two more decimals than it had; empty stays empty."""
    return f"{float(text) * factor:.{decimals(text) + 2}f}" if text else text


def centred_mean(values, half):
    out = []
    for k in range(len(values)):
        window = values[max(0, k - half):k + half + 1]
        out.append(sum(window) / len(window))
    return out


def cell_ocv_at_25c():
    """The model's cell open-circuit voltage at 25 C as a function of SOC (0..1), linear between rows."""
    soc, ocv, column_k = [], [], None
    with open(OCV_TABLE) as f:
        for line in f:
            cells = [c.strip() for c in line.split(",")]
            if line.startswith("#"):
                continue
            if column_k is None:
                column_k = cells.index("298.15")
                continue
            soc.append(float(cells[0]))
            ocv.append(float(cells[column_k]))

    def at(x):
        j = min(max(bisect.bisect_left(soc, x), 1), len(soc) - 1)
        return ocv[j - 1] + (x - soc[j - 1]) / (soc[j] - soc[j - 1]) * (ocv[j] - ocv[j - 1])
    return at


def pack_response(t, amps, volts, soc, ocv):
    """(R_fast, R_slow) [ohm] of the trip's own pack: its voltage regressed on the open-circuit
    voltage of its recorded SoC, its current and its current low-passed at SLOW_S. TripA26 (20 C):
    0.089 and 0.083 ohm; TripB30 (5 C): 0.165 and 0.145. A constant load sees their sum, which a
    fast regression of dV on dI (0.084 ohm on TripA26) would miss by half."""
    rows, y, slow = [], [], amps[0]
    for k in range(len(t)):
        if k:
            slow += (1.0 - math.exp(-(t[k] - t[k - 1]) / SLOW_S)) * (amps[k] - slow)
        if k % 5 == 0 and soc[k] is not None:
            rows.append([1.0, CELLS * ocv(soc[k]), -amps[k], -slow])
            y.append(volts[k])
    _, _, r_fast, r_slow = least_squares(rows, y)
    return r_fast, r_slow


def main():
    parser = argparse.ArgumentParser(description="Conceal a payload, hills or an electrical load in a real BMW i3 trip (bench/README.md).")
    parser.add_argument("trip")
    parser.add_argument("out")
    parser.add_argument("--payload", type=float, default=0.0, help="extra mass, kg")
    parser.add_argument("--hills", type=float, default=0.0, help="amplitude of the added hills, m")
    parser.add_argument("--wavelength", type=float, default=2000.0, help="distance from one crest to the next, m")
    parser.add_argument("--load", type=float, default=0.0, help="electrical load drawn from the pack all along, W")
    parser.add_argument("--heater-scale", type=float, default=1.0, help="the recorded heater's draw times this")
    parser.add_argument("--until", type=float, default=math.inf, help="end the trip at this time, s")
    parser.add_argument("--ambient-shift", type=float, default=0.0, help="kelvin added to the ambient temperature columns")
    args = parser.parse_args()

    header, rows = read_log(args.trip)
    rows = [r for r in rows if float(r[column(header, "Time")]) <= args.until]
    t_k, v_k, z_k = column(header, "Time"), column(header, "Velocity"), column(header, "Elevation")
    a_k, tau_k = column(header, "Longitudinal Acceleration"), column(header, "Motor Torque")
    u_k, i_k, soc_k = column(header, "Battery Voltage"), column(header, "Battery Current"), column(header, "SoC")
    heater_u_k, heater_i_k = column(header, "Heater Voltage"), column(header, "Heater Current")
    heater_power_ks = [column(header, "Heating Power CAN"), column(header, "Heating Power LIN")]
    ambient_ks = [k for k, name in enumerate(header) if name.startswith("Ambient Temperature")]

    t = [float(r[t_k]) for r in rows]
    v = [float(r[v_k]) / 3.6 for r in rows]
    dt = (t[-1] - t[0]) / (len(t) - 1)
    specific_force = centred_mean([float(r[a_k]) for r in rows], max(1, int(round(SMOOTH_S / dt / 2))))

    ocv = cell_ocv_at_25c()
    socs, soc = [], None  # the recorded SoC, the last present, 0..1
    for r in rows:
        soc = float(r[soc_k]) / 100.0 if r[soc_k] else soc
        socs.append(soc)
    r_fast, r_slow = pack_response(t, [-float(r[i_k]) for r in rows], [float(r[u_k]) for r in rows], socs, ocv)
    slow_amps = 0.0  # the extra current low-passed at SLOW_S
    distance = charge = energy = 0.0  # m; extra A*s and J out of the pack
    k_wave = 2.0 * math.pi / args.wavelength
    for k, r in enumerate(rows):
        if k:
            distance += 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1])
        slope = args.hills * k_wave * math.cos(k_wave * distance)  # rise over run of the added hills
        g_along = G * math.sin(math.atan(slope))
        moving = v[k] > 0.1
        force = 0.0
        if moving:
            force = args.payload * (specific_force[k] + g_along + G * CRR) + MASS * g_along
        d_tau = force * R_WHEEL / RATIO
        tau = float(r[tau_k]) + d_tau
        d_shaft = d_tau * v[k] / R_WHEEL * RATIO
        heater = float(r[heater_u_k] or 0.0) * float(r[heater_i_k] or 0.0)
        d_elec = (d_shaft / ETA_MOTOR if tau > 0 else d_shaft * ETA_MOTOR) + args.load + (args.heater_scale - 1.0) * heater
        d_amps = d_elec / float(r[u_k])  # more discharge; the log's current is negative when discharging
        if k:
            charge += d_amps * dt
            energy += d_elec * dt
        r[z_k] = shifted(r[z_k], args.hills * math.sin(k_wave * distance), 2)
        r[a_k] = shifted(r[a_k], g_along)
        r[tau_k] = shifted(r[tau_k], d_tau, 1)
        if args.heater_scale != 1.0:
            for h_k in [heater_i_k] + heater_power_ks:
                r[h_k] = scaled(r[h_k], args.heater_scale)
        r[i_k] = shifted(r[i_k], -d_amps, 2)
        if k:
            slow_amps += (1.0 - math.exp(-(t[k] - t[k - 1]) / SLOW_S)) * (d_amps - slow_amps)
        d_ocv = CELLS * (ocv(socs[k]) - ocv(socs[k] - charge / Q_PACK_AS))
        r[u_k] = shifted(r[u_k], -r_fast * d_amps - r_slow * slow_amps - d_ocv, 2)
        r[soc_k] = shifted(r[soc_k], -100.0 * charge / Q_PACK_AS)  # TripB30 lacks two SoC samples: they stay missing
        for a in ambient_ks:
            r[a] = shifted(r[a], args.ambient_shift)
    write_log(args.out, header, rows)
    print(f"{args.trip}: {args.payload:g} kg, hills of {args.hills:g} m, a load of {args.load:g} W and the heater "
          f"x{args.heater_scale:g} concealed, until {min(args.until, t[-1]):g} s, ambient {args.ambient_shift:+g} K, "
          f"{energy / 1e6:.3f} MJ more out of the pack, {charge / 3600:.2f} Ah; the pack's own response "
          f"{r_fast:.3f} + {r_slow:.3f} ohm -> {args.out}")


if __name__ == "__main__":
    main()
