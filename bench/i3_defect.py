#!/usr/bin/env python3
"""Put a recording defect into a real BMW i3 trip: the log a faulty logger would have written.

    bench/i3_defect.py TRIP.csv OUT.csv [--interpolate COLUMN:T0:T1] [--stuck COLUMN:T0:T1]
                                         [--spike COLUMN:T:DELTA] [--gap T0:T1]

--interpolate: every sample of COLUMN strictly between times T0 and T1 is replaced by the straight
  line between the samples at T0 and T1, as a logger fills a dropout.
--stuck: COLUMN keeps its value at T0 until T1, as a frozen sensor or CAN message.
--spike: the one sample of COLUMN nearest T is moved by DELTA (in the column's unit).
--gap: the rows strictly between T0 and T1 are absent, as when the logger stopped.
COLUMN is the start of a log column's name ("Battery Current"), or "all" for every column but
time. Each option may be given more than once. Values are written with the column's own decimals;
the file's format (';', Latin-1) is kept.

What it tests: lever's defect rules (docs/diagnose.md, "Recording defects") on a real trip's own
noise, quantization and resampling, where tests/test_recording_defects.cpp has generated ones.
Plain Python, no numpy.
"""
import argparse
import bisect

from i3_log import column, read_log, write_log


def decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


def columns(header, name):
    return list(range(1, len(header))) if name == "all" else [column(header, name)]


def span(t, t0, t1):
    """Indices of the samples at T0 and T1 (the nearest at or after each)."""
    return bisect.bisect_left(t, t0), min(bisect.bisect_left(t, t1), len(t) - 1)


def interpolate(rows, k, a, b):
    if not rows[a][k] or not rows[b][k]:
        return  # a column with no sample at either end is left as it is
    x0, x1 = float(rows[a][k]), float(rows[b][k])
    places = max(decimals(r[k]) for r in rows)  # the logger's own format, not the two ends' (5.5 and 5)
    for j in range(a + 1, b):
        rows[j][k] = f"{x0 + (x1 - x0) * (j - a) / (b - a):.{places}f}"


def stick(rows, k, a, b):
    for j in range(a + 1, b + 1):
        rows[j][k] = rows[a][k]


def main():
    parser = argparse.ArgumentParser(description="Put a recording defect into a real BMW i3 trip (bench/README.md).")
    parser.add_argument("trip")
    parser.add_argument("out")
    parser.add_argument("--interpolate", action="append", default=[], metavar="COLUMN:T0:T1")
    parser.add_argument("--stuck", action="append", default=[], metavar="COLUMN:T0:T1")
    parser.add_argument("--spike", action="append", default=[], metavar="COLUMN:T:DELTA")
    parser.add_argument("--gap", action="append", default=[], metavar="T0:T1")
    args = parser.parse_args()

    header, rows = read_log(args.trip)
    time_k = column(header, "Time")
    t = [float(r[time_k]) for r in rows]
    said = []
    for specs, fill, word in ((args.interpolate, interpolate, "interpolated"), (args.stuck, stick, "stuck")):
        for spec in specs:
            name, t0, t1 = spec.rsplit(":", 2)
            a, b = span(t, float(t0), float(t1))
            for k in columns(header, name):
                fill(rows, k, a, b)
            said.append(f"{name} {word} {t[a]:g}-{t[b]:g} s")
    for spec in args.spike:
        name, at, delta = spec.rsplit(":", 2)
        j, _ = span(t, float(at), float(at))
        for k in columns(header, name):
            if rows[j][k]:
                rows[j][k] = f"{float(rows[j][k]) + float(delta):.{decimals(rows[j][k])}f}"
        said.append(f"{name} spike of {delta} at {t[j]:g} s")
    for spec in args.gap:
        t0, t1 = (float(x) for x in spec.split(":"))
        kept = [r for r, tt in zip(rows, t) if not t0 < tt < t1]
        said.append(f"gap {t0:g}-{t1:g} s ({len(rows) - len(kept)} rows)")
        rows, t = kept, [tt for tt in t if not t0 < tt < t1]
    write_log(args.out, header, rows)
    print(f"{args.trip}: {'; '.join(said) or 'nothing changed'} -> {args.out}")


if __name__ == "__main__":
    main()
