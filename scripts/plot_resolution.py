#!/usr/bin/env python3
"""The resolution study's table and figure (examples/14-resolution): E_eff
of square prisms against their section in Rmax, one DE size, one parameter
set.

    plot_resolution.py RESULT_DIR [--band 0.05]

Reads RESULT_DIR/a<section>-l<length>/summary.json; writes table.md and
resolution.png into RESULT_DIR and prints the table and the converged
resolution: the thinnest section in Rmax from which every thicker prism of
length twice its section has an E within `--band` of the thickest one's."""
import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--band", type=float, default=0.05)
    args = p.parse_args()
    d = pathlib.Path(args.dir)
    runs = []
    for s in sorted(d.glob("a*-l*/summary.json")):
        a, l = (float(x) for x in s.parent.name[1:].split("-l"))
        j = json.loads(s.read_text())
        rmax = j["padding"]["rmax"]
        runs.append({"a": a, "l": l, "across": a / rmax, "des": j["result"]["particles"],
                     "e": j["result"]["young_modulus"], "nu": j["result"]["poisson_ratio"]})
    if not runs:
        raise SystemExit(f"{d}: no a*-l*/summary.json")
    square = sorted((r for r in runs if abs(r["l"] - 2 * r["a"]) < 1e-9), key=lambda r: r["a"])
    ref = square[-1]["e"]
    converged = None
    for k in range(len(square)):
        if all(abs(r["e"] / ref - 1) <= args.band for r in square[k:]):
            converged = square[k]["across"]
            break
    lines = ["| section [m] | length [m] | section / Rmax | DEs | E [GPa] | nu | E against the thickest |",
             "|---|---|---|---|---|---|---|"]
    for r in sorted(runs, key=lambda r: (r["a"], r["l"])):
        lines.append(f"| {r['a']:g} | {r['l']:g} | {r['across']:.1f} | {r['des']} | {r['e'] / 1e9:.2f} | "
                     f"{r['nu']:.3f} | {(r['e'] / ref - 1) * 100:+.1f} % |")
    lines.append("")
    lines.append(f"Converged within {args.band * 100:.0f} % from {converged:.1f} Rmax across (length twice the section).")
    (d / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([r["across"] for r in square], [r["e"] / 1e9 for r in square], "o-", label="length 2 x section")
    long = [r for r in runs if r not in square]
    if long:
        ax.plot([r["across"] for r in long], [r["e"] / 1e9 for r in long], "s", label="length 4 x section")
    ax.axhspan(ref * (1 - args.band) / 1e9, ref * (1 + args.band) / 1e9, color="0.88",
               label=f"thickest +-{args.band * 100:.0f} %")
    if converged:
        ax.axvline(converged, color="k", ls=":", lw=0.8)
    ax.set_xlabel("section / Rmax")
    ax.set_ylabel("E_eff [GPa]")
    ax.set_title("Resolution: one DE size and parameter set, prisms in compression", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(d / "resolution.png", dpi=120)
    print(f"wrote {d / 'resolution.png'}")


if __name__ == "__main__":
    main()
