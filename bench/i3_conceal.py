#!/usr/bin/env python3
"""Conceal a known effect in a real BMW i3 trip: the log the car would have written with it.

    bench/i3_conceal.py TRIP.csv OUT.csv [--payload KG] [--hills METRES [--wavelength METRES]]

--payload KG: the car carries KG more. The extra mass needs the extra force KG*(f + g*Crr) while
  the car moves, f being what the car's own accelerometer reads (the specific force
  der(v) + g*sin(grade): the road's true grade is in it, not the map's) and Crr the EPA road
  load's rolling share (A over the test weight's weight).
--hills METRES: the road rises and falls by METRES either side of the recorded elevation, a sine
  over the distance driven (--wavelength, default 2000 m). The recorded elevation and the
  accelerometer carry the hills, and the car's weight (the model's test weight plus any payload)
  pulls along their slope.

Either force reaches the logged motor torque through the wheel radius and the reduction; the
motor's electrical power grows by the extra shaft power over an efficiency (divided by it in
traction, times it in regeneration), and the logged current, voltage and SoC move with it. At
rest the brakes hold the car and nothing changes. Every other column, and the file's format
(';', Latin-1), is kept.

What it tests: effects lever must find in a real trip's own noise, drive line and road, where the
generated logs of tests/test_diagnose_logs.cpp have only the model's. The constants are the
public specifications in models/bmw_i3.toml; the efficiency and pack resistance are round
figures (their error moves the electrical channels by a few per cent of the effect's own share).
Plain Python, no numpy.
"""
import argparse
import math

from i3_log import column, read_log, write_log

G = 9.80665
MASS = 1417.5             # kg, the model's EPA test weight
R_WHEEL = 0.339           # m, models/bmw_i3.toml
RATIO = 9.665             # single-speed reduction
CRR = 101.9 / (MASS * G)  # EPA target A over the test weight's weight
ETA_MOTOR = 0.90          # motor and inverter, a round figure
R_PACK = 0.15             # ohm, 96 cells of about 1.5 mOhm
Q_PACK_AS = 60.0 * 3600.0  # 60 Ah
SMOOTH_S = 1.0            # the accelerometer's scatter averaged over this (centred)


def decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


def shifted(text, delta, at_least=0):
    """The number in `text` moved by delta, written with its own decimals; empty stays empty."""
    if not text:
        return text
    return f"{float(text) + delta:.{max(at_least, decimals(text))}f}"


def centred_mean(values, half):
    out = []
    for k in range(len(values)):
        window = values[max(0, k - half):k + half + 1]
        out.append(sum(window) / len(window))
    return out


def main():
    parser = argparse.ArgumentParser(description="Conceal a payload or hills in a real BMW i3 trip (bench/README.md).")
    parser.add_argument("trip")
    parser.add_argument("out")
    parser.add_argument("--payload", type=float, default=0.0, help="extra mass, kg")
    parser.add_argument("--hills", type=float, default=0.0, help="amplitude of the added hills, m")
    parser.add_argument("--wavelength", type=float, default=2000.0, help="distance from one crest to the next, m")
    args = parser.parse_args()

    header, rows = read_log(args.trip)
    t_k, v_k, z_k = column(header, "Time"), column(header, "Velocity"), column(header, "Elevation")
    a_k, tau_k = column(header, "Longitudinal Acceleration"), column(header, "Motor Torque")
    u_k, i_k, soc_k = column(header, "Battery Voltage"), column(header, "Battery Current"), column(header, "SoC")

    t = [float(r[t_k]) for r in rows]
    v = [float(r[v_k]) / 3.6 for r in rows]
    dt = (t[-1] - t[0]) / (len(t) - 1)
    specific_force = centred_mean([float(r[a_k]) for r in rows], max(1, int(round(SMOOTH_S / dt / 2))))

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
        d_elec = d_shaft / ETA_MOTOR if tau > 0 else d_shaft * ETA_MOTOR
        d_amps = d_elec / float(r[u_k])  # more discharge; the log's current is negative when discharging
        if k:
            charge += d_amps * dt
            energy += d_elec * dt
        r[z_k] = shifted(r[z_k], args.hills * math.sin(k_wave * distance), 2)
        r[a_k] = shifted(r[a_k], g_along)
        r[tau_k] = shifted(r[tau_k], d_tau, 1)
        r[i_k] = shifted(r[i_k], -d_amps, 2)
        r[u_k] = shifted(r[u_k], -R_PACK * d_amps, 2)
        r[soc_k] = shifted(r[soc_k], -100.0 * charge / Q_PACK_AS)  # TripB30 lacks two SoC samples: they stay missing
    write_log(args.out, header, rows)
    print(f"{args.trip}: {args.payload:g} kg and hills of {args.hills:g} m concealed, "
          f"{energy / 1e6:.3f} MJ more out of the pack, {charge / 3600:.2f} Ah -> {args.out}")


if __name__ == "__main__":
    main()
