#!/usr/bin/env python3
"""Writes the BMW i3 (60 Ah NMC) cell tables over SOC and temperature read by BatteryPack
(components/battery_pack.toml) from the measured 25 C Leaf-cell data the Volt's tables use.

    python3 models/bmw_i3/battery/make_tables.py

The proxy data and the temperature model are the Volt's (models/volt/battery/make_tables.py,
docs/battery-pack.md); only the capacity scaling differs:
  - OCV(SOC, 25 C), R0/R1/R2/C1/C2(SOC, 25 C): measured on the ORNL Leaf cell (30.51 Ah), scaled to a
    60 Ah i3 cell: resistances by 30.51/60, capacitances by 60/30.51 (same time constants R*C).
  - temperature: resistances Arrhenius, capacitances constant, OCV -0.1 mV/K (the Volt's model).
The Leaf data are read where the Volt keeps them (models/volt/battery/), not copied.
"""
import importlib.util
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
VOLT_BATTERY = os.path.join(HERE, "..", "..", "volt", "battery")

sys.dont_write_bytecode = True  # leave no __pycache__ in models/volt/battery/
# The Volt script's data reader, Arrhenius model and constants, so the two sets of tables cannot
# drift apart in anything but the capacity.
_spec = importlib.util.spec_from_file_location("volt_tables", os.path.join(VOLT_BATTERY, "make_tables.py"))
volt = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(volt)

I3_CELL_AH = 60.0  # Samsung SDI prismatic NMC cell (../shared/data/bmw_i3/README.md)
R_SCALE = volt.LEAF_CELL_AH / I3_CELL_AH
# One activation energy for all three resistances, R0's: identified from the i3's own logs
# (README.md here, "Temperature"). Ecker's 48.5 and 30.3 kJ/mol for R1 and R2 put 10 V of slow
# polarisation on the pack at 4 C that the winter trip's voltage does not show.
ACTIVATION_ENERGY = {kind: volt.ACTIVATION_ENERGY["r0"] for kind in ("r0", "r1", "r2")}


def arrhenius(kind, t):
    return math.exp(ACTIVATION_ENERGY[kind] / volt.GAS_CONSTANT * (1.0 / t - 1.0 / volt.T_REF))


def write_grid(name, comment, socs, temperatures_k, value):
    with open(os.path.join(HERE, name), "w") as f:
        for line in comment:
            f.write("# " + line + "\n")
        f.write("SOC\\T[K], " + ", ".join(f"{t:.2f}" for t in temperatures_k) + "\n")
        for soc in socs:
            f.write(f"{soc:.4f}, " + ", ".join(f"{value(soc, t):.9g}" for t in temperatures_k) + "\n")


def main():
    temperatures_k = [c + 273.15 for c in volt.TEMPERATURES_C]
    provenance = [
        "Written by make_tables.py (same folder) from models/volt/battery/leaf_cell_ocv_25C_restpoints.csv",
        "and leaf_cell_2rc_25C.csv: ORNL 2013 Nissan Leaf cell, github.com/batterysim/nissan-leaf-data (MIT),",
        "DOI 10.5281/zenodo.2580327. BMW i3 cell of 60 Ah (NMC); models/bmw_i3/battery/README.md.",
        "Rows: SOC [-]; columns: cell temperature [K] (-20 .. 55 C). Outside the grid the values are held.",
    ]

    _, ocv_rows = volt.data_rows("leaf_cell_ocv_25C_restpoints.csv")
    ocv_25 = {soc: ocv for soc, ocv in sorted(ocv_rows)}
    write_grid(
        "i3_cell_ocv.csv",
        ["Cell open-circuit voltage [V] over SOC and temperature."] + provenance + [
            "MEASURED: the 25 C column (1 h rest points of the Leaf cell, taken unchanged on the same SOC scale).",
            f"MODELLED: other temperatures, OCV(T) = OCV(25 C) + ({volt.OCV_PER_KELVIN * 1e3:g} mV/K)*(T - 298.15 K),",
            "as for the Volt (docs/battery-pack.md).",
        ],
        sorted(ocv_25), temperatures_k,
        lambda soc, t: ocv_25[soc] + volt.OCV_PER_KELVIN * (t - volt.T_REF))

    header, fit_rows = volt.data_rows("leaf_cell_2rc_25C.csv")
    column = {name: k for k, name in enumerate(header)}
    fits = {row[column["soc_at_pulse_start"]]: row for row in fit_rows
            if row[column["soc_at_pulse_start"]] not in volt.POOR_FIT_SOCS}
    socs = sorted(fits)
    scaling = [
        f"MEASURED at 25 C on the 30.51 Ah Leaf cell, scaled to 60 Ah: R x {R_SCALE:.5f}, C x {1 / R_SCALE:.5f}",
        "(tau = R*C as measured). The poor fits at SOC 0.9999 and 0.1651 are left out: below SOC",
        f"{socs[0]:.4f} and above {socs[-1]:.4f} the table holds its edge row.",
    ]
    for kind, label in (("r0", "series resistance R0"), ("r1", "fast RC resistance R1"), ("r2", "slow RC resistance R2")):
        ea = ACTIVATION_ENERGY[kind]
        write_grid(
            f"i3_cell_{kind}.csv",
            [f"Cell {label} [Ohm] over SOC and temperature."] + provenance + scaling + [
                f"MODELLED: other temperatures, Arrhenius R(T) = R(25 C)*exp(Ea/Rg*(1/T - 1/298.15 K)) with",
                f"Ea = {ea / 1e3:.1f} kJ/mol, Rg = {volt.GAS_CONSTANT} J/(mol*K): Ecker et al. 2015 (JES 162 A1836) for R0,",
                "and for R1 and R2 too as the i3's logs show (README.md, \"Temperature\").",
            ],
            socs, temperatures_k,
            lambda soc, t, kind=kind: fits[soc][column[kind.upper() + "_ohm"]] * R_SCALE * arrhenius(kind, t))
    for kind, label in (("c1", "fast RC capacitance C1"), ("c2", "slow RC capacitance C2")):
        write_grid(
            f"i3_cell_{kind}.csv",
            [f"Cell {label} [F] over SOC (one temperature column: constant in temperature)."] + provenance[:3] +
            scaling + ["MODELLED: no temperature dependence (tau then scales with the resistance)."],
            socs, [volt.T_REF],
            lambda soc, t, kind=kind: fits[soc][column[kind.upper() + "_F"]] / R_SCALE)

    # Pack energy behind the OCV, SOC 0 .. 1 (trapezoids; held below the lowest rest point).
    points = sorted(ocv_25.items())
    mean_ocv = points[0][0] * points[0][1] + sum(
        (s1 - s0) * (v0 + v1) / 2 for (s0, v0), (s1, v1) in zip(points, points[1:]))
    print(f"96s1p pack of {I3_CELL_AH:g} Ah cells: {96 * I3_CELL_AH * mean_ocv / 1e3:.2f} kWh "
          f"(mean cell OCV {mean_ocv:.4f} V; published 21.6-22 kWh gross)")


if __name__ == "__main__":
    main()
