#!/usr/bin/env python3
"""Curves of a zone run (`demix run` with test = "zones"): the reaction of
every zone, platen and FE drive over time (its largest component), and the
energy balance: what was brought (the energy at t = 0 and the work), the
kinetic and elastic energy, and where the rest went (fracture of the
links, friction, steel plasticity, the bond), each mechanism the run has.

usage: plot_zones.py RUN_DIR   (holding series.csv; writes reactions.png)
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_impact import energy_balance  # noqa: E402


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
    b = energy_balance(rows)
    ae.plot(t, [b["e0"] + w for w in b["work"]], "k:", label="brought (at t = 0, and the work)")
    ae.plot(t, b["kinetic"], label="kinetic")
    ae.plot(t, b["elastic"], label="elastic")
    for key, label in (("fracture", "fracture of the links"), ("friction", "DE-DE friction"),
                       ("fe_friction", "DE-FE friction"), ("plastic", "steel plasticity"), ("bond", "bond")):
        if b[key] is not None and any(b[key]):
            ae.plot(t, b[key], "--", label=f"dissipated: {label}")
    ae.set_xlabel("time [ms]")
    ae.set_ylabel("energy [J]")
    ae.grid(alpha=0.3)
    ae.legend(fontsize=8)
    try:
        title = json.loads((out / "summary.json").read_text()).get("title", "")
    except (OSError, ValueError):
        title = ""  # plotted before summary.json is written
    fig.suptitle(title or out.name)
    fig.tight_layout()
    fig.savefig(out / "reactions.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
