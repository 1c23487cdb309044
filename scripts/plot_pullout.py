#!/usr/bin/env python3
"""Mean bond stress against free-end slip of a pull-out run, over the fib
MC2010 curve it was given.

    plot_pullout.py RESULT_DIR [--diameter 0.012] [--bonded 0.06] [--fck 25e6] [--s3 0.007]

Reads RESULT_DIR/series.csv (columns pull_fy and free_end_uy), writes
RESULT_DIR-bond-slip.png, beside the folder (demix replaces its own result
folder on a rerun, never one holding files it did not write), and prints
tau_max and the slip at the peak."""
import argparse
import csv
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def mc2010(s, tau_max, s1, s2, s3, tau_f, alpha=0.4):
    s = abs(s)
    if s <= s1:
        return tau_max * (s / s1) ** alpha
    if s <= s2:
        return tau_max
    if s <= s3:
        return tau_max - (tau_max - tau_f) * (s - s2) / (s3 - s2)
    return tau_f


def bond_curve(d: pathlib.Path, diameter, bonded, fck, s3):
    """A pull-out run's curve and figures: the mean bond stress F / (pi phi
    l_b) against the free-end slip, its peak and the slip there and at 95 %
    of it, and demix calibrate's curve error: the RMS of tau - tau_MC2010
    over 200 slips on (0, s3], over MC2010's tau_max, on the points of
    growing slip (None when the free end stopped short of s3)."""
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    surface = math.pi * diameter * bonded
    slip = [abs(float(r["free_end_uy"])) for r in rows]
    tau = [abs(float(r["pull_fy"])) / surface for r in rows]
    tau_max = 2.5 * math.sqrt(fck / 1e6) * 1e6
    law = lambda s: mc2010(s, tau_max, 1e-3, 2e-3, s3, 0.4 * tau_max)
    k = max(range(len(tau)), key=lambda i: tau[i])
    first = next(i for i in range(len(tau)) if tau[i] >= 0.95 * tau[k])
    pts = [(0.0, 0.0)]
    for s_, t_ in zip(slip, tau):
        if s_ > pts[-1][0]:
            pts.append((s_, t_))
    error = None
    if pts[-1][0] >= s3:
        total, j = 0.0, 1
        for i in range(1, 201):
            at = s3 * i / 200
            while pts[j][0] < at:
                j += 1
            w = (at - pts[j - 1][0]) / (pts[j][0] - pts[j - 1][0])
            total += (((1 - w) * pts[j - 1][1] + w * pts[j][1] - law(at)) / tau_max) ** 2
        error = math.sqrt(total / 200)
    return {"slip": slip, "tau": tau, "tau_max_mc2010": tau_max, "tau_max": tau[k], "slip_at_peak": slip[k],
            "slip_at_95": slip[first], "curve_error": error}


def main():
    a = argparse.ArgumentParser()
    a.add_argument("dir")
    a.add_argument("--diameter", type=float, default=0.012)
    a.add_argument("--bonded", type=float, default=0.06)
    a.add_argument("--fck", type=float, default=25e6)
    a.add_argument("--s3", type=float, default=0.007)
    args = a.parse_args()
    d = pathlib.Path(args.dir)
    c = bond_curve(d, args.diameter, args.bonded, args.fck, args.s3)
    slip, tau, tau_max = c["slip"], c["tau"], c["tau_max_mc2010"]
    print(f"tau_max = {c['tau_max'] / 1e6:.2f} MPa at a free-end slip of {c['slip_at_peak'] * 1e3:.3f} mm "
          f"(MC2010: {tau_max / 1e6:.2f} MPa from 1 to 2 mm)")
    print(f"95 % of the peak at a free-end slip of {c['slip_at_95'] * 1e3:.3f} mm")
    if c["curve_error"] is not None:
        print(f"curve error over 0 to s3 = {args.s3 * 1e3:g} mm: {100 * c['curve_error']:.2f} %")
    else:
        print(f"the free end reached {max(slip) * 1e3:.2f} mm only, short of s3 = {args.s3 * 1e3:g} mm: no curve error")
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    ax.plot([s * 1e3 for s in slip], [t / 1e6 for t in tau], label="demix: F / (pi phi l_b)")
    grid = [i * max(slip + [args.s3 * 1.2]) / 200 for i in range(201)]
    ax.plot([s * 1e3 for s in grid], [mc2010(s, tau_max, 1e-3, 2e-3, args.s3, 0.4 * tau_max) / 1e6 for s in grid],
            "--", label="fib MC2010, confined, good bond")
    ax.set_xlabel("free-end slip [mm]")
    ax.set_ylabel("mean bond stress [MPa]")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(d.parent / (d.name + "-bond-slip.png"), dpi=150)


if __name__ == "__main__":
    main()
