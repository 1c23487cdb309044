#!/usr/bin/env python3
"""The figures of a tie in tension (seed Figs. 21-24) from a demix run, and
its crack spacing against the codes' maximum spacing s_r,max.

    plot_tie.py RESULT_DIR [--width 0.1] [--diameter 0.012] [--length 1.15]
                [--bar-length 1.25] [--steel 210e9,550e6,2e9]

Reads series.csv (drives west/east, probes west_end/east_end, the bar's
rebar_* columns), bar_profile.csv and summary.json; writes RESULT_DIR-tie.png beside the folder (force
against elongation over the bare bar, the crack count, the bar's stress
and slip along its length) and prints the figures docs/validation/tie.md
quotes. EC2 (EN 1992-1-1, 7.3.4): s_r,max = 3.4 c + 0.8 * 1.0 * 0.425 phi /
rho; fib MC2010 (7.6.4): s_r,max = 2 (c + phi / (7.2 rho)), c the cover."""
import argparse
import csv
import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def bare_bar(strain, e, fy, et):
    """Bilinear steel: stress at a strain."""
    ey = fy / e
    return e * strain if strain <= ey else fy + et * (strain - ey)


def section(width, diameter):
    """Tie theory for a square section with one central bar [m]: the bar's
    area, the cover c, rho, the transfer length l_t = phi / (7.2 rho)
    (tau_bm = 1.8 f_ctm), and the codes' maximum spacing, EC2's and fib
    MC2010's."""
    area = math.pi * diameter ** 2 / 4
    c = 0.5 * (width - diameter)
    rho = area / (width ** 2 - area)
    return {"area": area, "cover": c, "rho": rho, "lt": diameter / (7.2 * rho),
            "ec2": 3.4 * c + 0.8 * 1.0 * 0.425 * diameter / rho, "mc2010": 2 * (c + diameter / (7.2 * rho))}


def tie_force(row):
    """The tie's force in a row of series.csv: the mean of its two drives' [N]."""
    return 0.5 * (float(row["east_fx"]) - float(row["west_fx"]))


def main():
    a = argparse.ArgumentParser()
    a.add_argument("dir")
    a.add_argument("--width", type=float, default=0.1, help="side of the square section [m]")
    a.add_argument("--diameter", type=float, default=0.012)
    a.add_argument("--length", type=float, default=1.15, help="concrete length [m]")
    a.add_argument("--bar-length", type=float, default=1.25, help="bar length between the pulled ends [m]")
    a.add_argument("--steel", default="210e9,550e6,2e9", help="E, yield stress, tangent modulus [Pa]")
    args = a.parse_args()
    d = pathlib.Path(args.dir)
    e, fy, et = (float(x) for x in args.steel.split(","))
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    summary = json.loads((d / "summary.json").read_text())
    bar = summary["result"]["bars"][0]
    elong = [float(r["east_end_ux"]) - float(r["west_end_ux"]) for r in rows]
    force = [tie_force(r) for r in rows]
    cracks = [int(r["rebar_cracks"]) for r in rows]

    # The codes' maximum spacing for this section.
    sec = section(args.width, args.diameter)
    area, c, rho, ec2, mc2010, lt = (sec[k] for k in ("area", "cover", "rho", "ec2", "mc2010", "lt"))

    # Force at the first crack, and where the count stops growing.
    first = next((k for k, n in enumerate(cracks) if n > 0), None)
    final = cracks[-1]
    settled = next(k for k in range(len(cracks)) if all(n >= final - 1 for n in cracks[k:]))
    print(f"tie: rho = {100 * rho:.2f} %, cover c = {1000 * c:.1f} mm, transfer length phi/(7.2 rho) = {1000 * lt:.0f} mm")
    if first is not None:
        print(f"first crack at F = {force[first] / 1e3:.1f} kN (elongation {1000 * elong[first]:.3f} mm); "
              f"concrete tensile strength F / (A_c (1 + n rho)) = "
              f"{force[first] / ((args.width ** 2 - area) * (1 + e / 30e9 * rho)) / 1e6:.2f} MPa")
    print(f"cracks: {final} at the end, within one of that from F = {force[settled] / 1e3:.1f} kN "
          f"(elongation {1000 * elong[settled]:.3f} mm) on")
    s = bar["crack_spacing"]
    print(f"spacing: mean {1000 * s['mean']:.0f} mm, min {1000 * s['min']:.0f}, max {1000 * s['max']:.0f}; "
          f"s_r,max EC2 {1000 * ec2:.0f} mm, MC2010 {1000 * mc2010:.0f} mm")
    widths = [x["width"] for x in bar["cracks"]]
    print("crack positions along the bar [mm] / widths [mm]: " +
          ", ".join(f"{1000 * x['position']:.0f}/{1000 * x['width']:.3f}" for x in bar["cracks"]))
    # Tension stiffening: the tie's force over the bare bar's at the same elongation, before yield.
    pre = [k for k in range(len(rows)) if 0 < elong[k] and bare_bar(elong[k] / args.bar_length, e, fy, et) < 0.9 * fy]
    if pre:
        k = pre[-1]
        print(f"tension stiffening at {1000 * elong[k]:.2f} mm: F = {force[k] / 1e3:.1f} kN, bare bar "
              f"{bare_bar(elong[k] / args.bar_length, e, fy, et) * area / 1e3:.1f} kN")

    profiles = {}
    with open(d / "bar_profile.csv") as f:
        for r in csv.DictReader(f):
            profiles.setdefault(float(r["time"]), []).append(r)

    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    a0 = ax[0][0]
    a0.plot([1000 * x for x in elong], [x / 1e3 for x in force], label="tie (demix)")
    grid = [max(elong) * k / 100 for k in range(101)]
    a0.plot([1000 * x for x in grid], [bare_bar(x / args.bar_length, e, fy, et) * area / 1e3 for x in grid], "k--",
            label="bare bar")
    a0.set_xlabel("elongation between the bar ends [mm]")
    a0.set_ylabel("force [kN]")
    a0.legend()
    a0.set_title("force against elongation: tension stiffening")
    a1 = ax[0][1]
    a1.plot([1000 * x for x in elong], cracks)
    a1.set_xlabel("elongation [mm]")
    a1.set_ylabel(f"transverse cracks (opening >= {1e6 * bar['crack_min_width']:.0f} um)")
    a1.set_title("crack count: stabilised cracking")
    a2, a3 = ax[1]
    times = []
    for t in sorted(profiles):  # the frames, and the end unless a frame is there
        if t > 0 and (not times or t - times[-1] > 1e-6):
            times.append(t)
    for t in times:
        p = profiles[t]
        x = [1000 * float(r["position"]) for r in p]
        a2.plot(x, [float(r["axial_stress"]) / 1e6 for r in p], label=f"t = {1000 * t:.1f} ms", lw=1)
        linked = [r for r in p if int(r["links"])]  # elements with bond links
        a3.plot([1000 * float(r["position"]) for r in linked], [1000 * float(r["slip"]) for r in linked], lw=1)
    for cr in bar["cracks"]:
        a2.axvline(1000 * cr["position"], color="grey", lw=0.5)
        a3.axvline(1000 * cr["position"], color="grey", lw=0.5)
    a2.axhline(fy / 1e6, color="k", ls="--", lw=0.8)
    a2.set_xlabel("along the bar [mm] (cracks at the end in grey)")
    a2.set_ylabel("axial stress in the bar [MPa]")
    a2.legend(fontsize=7)
    a2.set_title("rebar stress: peaks at the cracks")
    a3.set_xlabel("along the bar [mm]")
    a3.set_ylabel("slip of the bar against the concrete [mm]")
    a3.set_title("slip")
    fig.tight_layout()
    out = d.parent / (d.name + "-tie.png")  # beside: a rerun of demix replaces its folder
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
