#!/usr/bin/env python3
"""The sensitivity table of the RC beam under impact: one row per run of
examples/13-beam-impact, read at a common time.

    impact_table.py [--at 0.005] [--centre 0.65] LABEL=RESULT_DIR ...

Per run, from series.csv at the last sample at or before --at: the peak
impact force, the impactor's speed, the kinetic energy (DEs and FE), the
bottom bars' midspan deflection, and what the links' fracture and the
DE-DE friction dissipated; from the last frame (scripts/plug_angle.py) the
angle of the plug's cracks on each side. Writes a Markdown table on
standard output. The impactor's speed is the slope of its travel over the
last 0.2 ms before --at. A run that ended (settled) before --at is read at
its end: the "read at" column gives each row's time."""
import argparse
import csv
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import plug_angle  # noqa: E402


def row_at(rows, t):
    before = [r for r in rows if float(r["time"]) <= t + 1e-12]
    if not before:
        sys.exit(f"no sample at or before t = {t} s")
    return before


def figures(d: pathlib.Path, at: float, centre: float):
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    for key in ("impactor_fz", "impactor_uz", "south_mid_uz", "north_mid_uz", "kinetic_energy"):
        if key not in rows[0]:
            sys.exit(f"{d}/series.csv: no column '{key}' (is it a run of examples/13-beam-impact?)")
    upto = row_at(rows, at)
    last = upto[-1]
    t1 = float(last["time"])
    back = [r for r in upto if float(r["time"]) <= t1 - 2e-4] or upto[:1]
    r0 = back[-1]
    dt = t1 - float(r0["time"])
    speed = -(float(last["impactor_uz"]) - float(r0["impactor_uz"])) / dt if dt > 0 else float("nan")
    out = {
        "time": t1,
        "peak": max(float(r["impactor_fz"]) for r in upto),
        "speed": speed,
        "kinetic": float(last["kinetic_energy"]),
        "bars": -0.5 * (float(last["south_mid_uz"]) + float(last["north_mid_uz"])),
        "fracture": float(last["fracture_energy"]) if "fracture_energy" in last else float("nan"),
        "friction": float(last["friction_energy"]) if "friction_energy" in last else float("nan"),
    }
    out["angles"] = plug_angle.crack_angles(d, centre)
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("runs", nargs="+", help="LABEL=RESULT_DIR")
    p.add_argument("--at", type=float, default=5e-3, help="the time the runs are compared at [s]")
    p.add_argument("--centre", type=float, default=0.65, help="x of the impact axis [m]")
    a = p.parse_args()
    print("| run | read at | peak force | impactor's speed | kinetic energy | bars' deflection | "
          "fracture | DE-DE friction | plug's cracks, west / east (last frame) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for spec in a.runs:
        label, sep, path = spec.partition("=")
        if not sep:
            sys.exit(f"'{spec}': expected LABEL=RESULT_DIR")
        f = figures(pathlib.Path(path), a.at, a.centre)
        w, e = f["angles"]
        print(f"| {label} | {1e3 * f['time']:.2f} ms | {f['peak'] / 1e3:,.0f} kN | {f['speed']:.2f} m/s | {f['kinetic']:,.0f} J | "
              f"{1e3 * f['bars']:.1f} mm | {f['fracture']:,.0f} J | {f['friction']:,.0f} J | {w:.0f} / {e:.0f} deg |")


if __name__ == "__main__":
    main()
