#!/usr/bin/env python3
"""How much the RC beam's impact result owes to one packing: runs of
examples/13-beam-impact that differ only in `packing.seed` (or in the last
bits of their arithmetic), side by side, with their mean and spread.

    impact_scatter.py [--residual 0.024] [--tolerance 0.15] [--out PNG] LABEL=RESULT_DIR ...

Per run: the DEs, the time the run ended, the bars' residual deflection
(mean over the last 5 ms, scripts/plot_impact.py) and its spread there, the
impactor's speed at the end, whether a bar broke, and the angle of the
plug's cracks on each side (scripts/plug_angle.py, the last frame). Then
the mean, the sample standard deviation and the range of the residual and
of the angles, and how many runs fall inside the test's band. A run that has
not settled (bars moving by 1 mm or more over the window, or a head keeping
1 % or more of the 8.3 m/s it came at) is listed and left out of the figures.
Writes a Markdown table on standard output, and with --out a plot of the
runs' midspan deflections over time against the test's band."""
import argparse
import csv
import json
import math
import pathlib
import statistics
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import plot_impact  # noqa: E402
import plug_angle  # noqa: E402

WINDOW = 5e-3  # [s], the settle test's window


def run_figures(d: pathlib.Path, centre: float):
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    for key in ("impactor_uz", "south_mid_uz", "north_mid_uz"):
        if not rows or key not in rows[0]:
            sys.exit(f"{d}/series.csv: no column '{key}' (is it a run of examples/13-beam-impact?)")
    summary = json.loads((d / "summary.json").read_text())
    out = plot_impact.end_state(rows, WINDOW)
    out["particles"] = summary.get("result", {}).get("particles")
    parts = summary.get("result", {}).get("fe_parts", [])
    out["broken_bars"] = sum(1 for p in parts if p.get("broken_elements", 0) > 0)
    out["angles"] = plug_angle.crack_angles(d, centre)
    return out


def spread_line(name, values, unit, digits):
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return f"| {name} | - | - | - |"
    sd = statistics.stdev(values) if len(values) > 1 else math.nan
    return (f"| {name} | {statistics.mean(values):.{digits}f} {unit} | {sd:.{digits}f} {unit} | "
            f"{min(values):.{digits}f} to {max(values):.{digits}f} {unit} |")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("runs", nargs="+", help="LABEL=RESULT_DIR")
    p.add_argument("--residual", type=float, default=0.024, help="the test's residual deflection [m]")
    p.add_argument("--tolerance", type=float, default=0.15, help="the band around it, as a fraction")
    p.add_argument("--centre", type=float, default=0.65, help="x of the impact axis [m]")
    p.add_argument("--out", help="a PNG of the midspan deflections over time")
    a = p.parse_args()
    runs = []
    for spec in a.runs:
        label, sep, path = spec.partition("=")
        if not sep:
            sys.exit(f"'{spec}': expected LABEL=RESULT_DIR")
        runs.append((label, run_figures(pathlib.Path(path), a.centre)))
    print("| run | DEs | ended at | residual deflection (spread) | against the test | impactor at the end | "
          "bars broken | plug's cracks, west / east |")
    print("|---|---|---|---|---|---|---|---|")
    for label, f in runs:
        w, e = f["angles"]
        state = f"{(f['residual'] / a.residual - 1) * 100:+.0f} %" if f["settled"] else "not settled"
        count = f"{f['particles']:,}" if f["particles"] else "-"
        print(f"| {label} | {count} | {f['time'] * 1e3:.2f} ms | {f['residual'] * 1e3:.1f} mm "
              f"({f['spread'] * 1e3:.2f}) | {state} | {f['head_speed']:.2f} m/s | {f['broken_bars']} | "
              f"{w:.0f} / {e:.0f} deg |")
    settled = [f for _, f in runs if f["settled"]]
    print()
    print(f"Over the {len(settled)} settled runs of {len(runs)}:")
    print()
    print("| figure | mean | standard deviation | range |")
    print("|---|---|---|---|")
    print(spread_line("residual deflection", [f["residual"] * 1e3 for f in settled], "mm", 1))
    print(spread_line("plug's crack, west", [f["angles"][0] for f in settled], "deg", 0))
    print(spread_line("plug's crack, east", [f["angles"][1] for f in settled], "deg", 0))
    inside = sum(1 for f in settled if abs(f["residual"] / a.residual - 1) <= a.tolerance)
    print()
    print(f"{inside} of {len(settled)} settled runs within {a.residual * 1e3:.0f} mm "
          f"+-{a.tolerance * 100:.0f} %.")
    if a.out:
        plot(runs, a)


def plot(runs, a):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.axhspan((1 - a.tolerance) * a.residual * 1e3, (1 + a.tolerance) * a.residual * 1e3, color="0.85",
               label=f"test: residual {a.residual * 1e3:.0f} mm +-{a.tolerance * 100:.0f} %")
    for label, f in runs:
        t, deflection = f["history"]
        ax.plot([x * 1e3 for x in t], [y * 1e3 for y in deflection], lw=1.2,
                label=f"{label}: {f['residual'] * 1e3:.1f} mm" + ("" if f["settled"] else " (not settled)"))
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("midspan deflection, bottom bars [mm]")
    ax.set_title("RC beam under impact: one run per packing")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}", file=sys.stderr)  # not into the table


if __name__ == "__main__":
    main()
