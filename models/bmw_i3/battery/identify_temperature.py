#!/usr/bin/env python3
"""How the i3 pack's resistances grow in the cold, read from the car's own logs: the pack model
alone (BatteryPack with these tables), driven by each trip's recorded current, against the
voltage the trip recorded. Heating, driving and everything else the car does only enter through
the current, so the fit says nothing about them.

    python3 models/bmw_i3/battery/identify_temperature.py [DATA]   # DATA: ../shared/data/bmw_i3

Needs build/lever. For each activation energy of R1 and R2 (R0 keeps Ecker's 17.1 kJ/mol) it
prints the voltage residual's RMS on each trip and its mean over 2-minute windows. Standard
library only; writes nothing in the repository (a temporary folder holds the tables and netlist).
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..", "..")
LEVER = os.path.join(ROOT, "build", "lever")
sys.dont_write_bytecode = True  # leave no __pycache__ beside the tables
sys.path.insert(0, HERE)
import make_tables  # noqa: E402  the tables' own constants (through the Volt's script)

RGAS, T_REF = make_tables.volt.GAS_CONSTANT, make_tables.volt.T_REF
# trip: start SOC and pack temperature (its first samples), as lever diagnose starts it
TRIPS = {"TripA26": (0.862, 19.0), "TripB30": (0.842, 4.0)}

PACK = """[model]
name = "i3 pack driven by a recorded current"
[components.battery]
type = "BatteryPack"
Ns = 96
Np = 1
Q_cell = "60 Ah"
m = "233 kg"
ocv_file = "{here}/i3_cell_ocv.csv"
r0_file = "{here}/i3_cell_r0.csv"
r1_file = "{tmp}/r1.csv"
r2_file = "{tmp}/r2.csv"
c1_file = "{here}/i3_cell_c1.csv"
c2_file = "{here}/i3_cell_c2.csv"
[components.ground]
type = "Ground"
[components.current]
type = "RecordedSignal"
file = "{tmp}/current.csv"
bound = 1
[components.source]
type = "SignalCurrent"
[connections]
plus = ["battery.p", "source.p"]
minus = ["battery.n", "source.n", "ground.p"]
reference = ["current.y", "source.i_ref"]
"""


def read_log(path):
    with open(path, encoding="latin-1", newline="") as f:
        rows = list(csv.reader(f, delimiter=";"))
    head = [h.strip() for h in rows[0]]
    col = {name: head.index(name) for name in ("Time [s]", "Battery Voltage [V]", "Battery Current [A]")}
    out = []
    for r in rows[1:]:
        t, v, i = (float(r[col[k]]) for k in ("Time [s]", "Battery Voltage [V]", "Battery Current [A]"))
        if not out or t > out[-1][0]:
            out.append((t, v, -i))  # the log's current is negative while discharging
    return out


def table_at(name, ea, path):
    """The shipped 25 C column of `name` with Arrhenius temperature dependence `ea` [J/mol]."""
    lines = open(os.path.join(HERE, f"i3_cell_{name}.csv")).read().splitlines()
    body = [l for l in lines if not l.startswith("#")]
    temps = [float(x) for x in body[0].split(",")[1:]]
    j = temps.index(T_REF)
    with open(path, "w") as f:
        f.write(body[0] + "\n")
        for row in body[1:]:
            cells = row.split(",")
            r25 = float(cells[1 + j])
            f.write(cells[0] + "," + ",".join(f"{r25 * math.exp(ea / RGAS * (1 / t - 1 / T_REF)):.9g}" for t in temps) + "\n")


def residual(tmp, trip, log):
    soc, temp = TRIPS[trip]
    with open(os.path.join(tmp, "current.csv"), "w") as f:
        f.write("time,value\n" + "".join(f"{t:g},{i:g}\n" for t, _, i in log))
    out = os.path.join(tmp, "pack.csv")
    subprocess.run([LEVER, "simulate", os.path.join(tmp, "pack.toml"), "--stop-time", str(log[-1][0]),
                    "--interval", "0.1", "--set", f"battery.SOC_start={soc}", "--set", f"battery.T_start={temp} C",
                    "--set", f"battery.T_amb={temp} C", "--signals", "battery.v", "-o", out], check=True,
                   capture_output=True)
    with open(out) as f:
        simulated = {round(float(r["time"]), 3): float(r["battery.v"]) for r in csv.DictReader(f)}
    dv = [v - simulated[round(t, 3)] for t, v, _ in log if round(t, 3) in simulated]
    windows = [sum(dv[k:k + 1200]) / len(dv[k:k + 1200]) for k in range(0, len(dv), 1200)]
    return math.sqrt(sum(x * x for x in dv) / len(dv)), windows


def main():
    data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "data", "bmw_i3")
    logs = {trip: read_log(os.path.join(data, trip + ".csv")) for trip in TRIPS}
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "pack.toml"), "w") as f:
            f.write(PACK.format(here=HERE, tmp=tmp))
        # Ecker's pair first, then one energy for both
        for ea1, ea2 in ((48.5e3, 30.3e3), (5e3, 5e3), (10e3, 10e3), (17.1e3, 17.1e3), (24e3, 24e3), (30.3e3, 30.3e3)):
            table_at("r1", ea1, os.path.join(tmp, "r1.csv"))
            table_at("r2", ea2, os.path.join(tmp, "r2.csv"))
            for trip, log in logs.items():
                rms, windows = residual(tmp, trip, log)
                print(f"Ea(R1, R2) = {ea1 / 1e3:4.1f}, {ea2 / 1e3:4.1f} kJ/mol  {trip}: voltage residual RMS {rms:.2f} V; "
                      "2-min means " + " ".join(f"{w:+.1f}" for w in windows))


if __name__ == "__main__":
    main()
