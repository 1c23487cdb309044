#!/usr/bin/env python3
"""The elastic modulus a beam's packing gives in three-point bending, from
a demix run of examples/13-beam-impact/static-bend.toml (or one like it).

    beam_stiffness.py RESULT_DIR [--span 1.0] [--width 0.15] [--height 0.2]
                      [--nu 0.21] [--deflection 1e-4] [--young 30e9]

The head zone is pushed down by `deflection` (reached at the end of its
ramp) and held: the mean force on it over the last fifth of the run, F,
over the deflection gives the stiffness K, and Timoshenko's simply
supported beam under a midspan load, delta = F L^3 / (48 E I) + F L / (4
kappa G A), kappa = 5/6, G = E / (2 (1 + nu)), gives E_eff = K (L^3 / (48
I) + L (1 + nu) / (2 kappa A)). The head's displacement includes the local
indentation under the loading line and over the supports; with the probes
mid, over_left and over_right (series.csv), the deflection of the neutral
axis at midspan from over the supports leaves it out."""
import argparse
import csv
import pathlib


def main():
    a = argparse.ArgumentParser()
    a.add_argument("dir")
    a.add_argument("--span", type=float, default=1.0)
    a.add_argument("--width", type=float, default=0.15)
    a.add_argument("--height", type=float, default=0.2)
    a.add_argument("--nu", type=float, default=0.21)
    a.add_argument("--deflection", type=float, default=1e-4)
    a.add_argument("--young", type=float, default=30e9, help="the modulus the material was identified for [Pa]")
    args = a.parse_args()
    with open(pathlib.Path(args.dir) / "series.csv") as f:
        rows = list(csv.DictReader(f))
    tail = rows[len(rows) * 4 // 5:]
    force = sum(abs(float(r["head_fz"])) for r in tail) / len(tail)
    supports = sum(abs(float(r["left_fz"])) + abs(float(r["right_fz"])) for r in tail) / len(tail)
    inertia = args.width * args.height ** 3 / 12
    area = args.width * args.height
    compliance = args.span ** 3 / (48 * inertia) + args.span * (1 + args.nu) / (2 * 5 / 6 * area)
    print(f"head force {force / 1e3:.2f} kN (supports {supports / 1e3:.2f} kN)")
    deflections = [("the head's displacement (with the indentation)", args.deflection)]
    if "mid_uz" in rows[0]:  # the neutral axis at midspan, from over the supports
        d = sum(-float(r["mid_uz"]) + 0.5 * (float(r["over_left_uz"]) + float(r["over_right_uz"])) for r in tail)
        deflections.append(("the neutral axis' deflection (probes)", d / len(tail)))
    for what, delta in deflections:
        young = force / delta * compliance
        print(f"{what}: {delta * 1e3:.4f} mm, K = {force / delta:.4g} N/m, E_eff = {young / 1e9:.2f} GPa by "
              f"Timoshenko beam theory, against {args.young / 1e9:g} GPa ({100 * (young / args.young - 1):+.1f} %)")


if __name__ == "__main__":
    main()
