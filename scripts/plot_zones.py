#!/usr/bin/env python3
"""Curves of a zone run (`demix run` with test = "zones"): the reaction of
every zone, platen and FE drive over time (its largest component), and the
energies with the kinetic-to-elastic ratio that tells a quasi-static run.

usage: plot_zones.py RUN_DIR   (holding series.csv; writes reactions.png)
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out: Path) -> None:
    with open(out / "series.csv") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    t = [1e3 * float(r["time"]) for r in rows]
    names = [k[:-3] for k in rows[0] if k.endswith("_fx")]
    fig, (ax, ae) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for n in names:
        comps = [[float(r[f"{n}_f{c}"]) for r in rows] for c in "xyz"]
        main_axis = max(range(3), key=lambda a: max(abs(v) for v in comps[a]))
        ax.plot(t, [1e-3 * v for v in comps[main_axis]], label=f"{n} ({'xyz'[main_axis]})")
    ax.set_ylabel("reaction [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    for key, label in (("kinetic_energy", "kinetic"), ("elastic_energy", "elastic"), ("work", "work")):
        ae.plot(t, [float(r[key]) for r in rows], label=label)
    ae.set_xlabel("time [ms]")
    ae.set_ylabel("energy [J]")
    ae.grid(alpha=0.3)
    ae.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "reactions.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
