#!/usr/bin/env python3
"""Curves of a `demix run` from its series.csv: stress against imposed strain,
and the energies (with the kinetic / elastic ratio of the quasi-static check).

usage: plot_run.py RESULT_DIR     writes RESULT_DIR/curves.png
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out: Path) -> None:
    rows = list(csv.DictReader((out / "series.csv").open()))
    summary = json.loads((out / "summary.json").read_text())
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    res = summary.get("result", {})
    # Compression is drawn positive, as papers draw it.
    sign = -1 if summary.get("test") == "compression" else 1
    a.plot([sign * 1e6 * e for e in col["nominal_strain"]], [sign * s / 1e6 for s in col["stress"]], "-",
           color="#2b6cb0")
    a.set_xlabel(("compressive " if sign < 0 else "") + "imposed strain [1e-6]")
    a.set_ylabel(("compressive " if sign < 0 else "") + "stress from the loaded zones [MPa]")
    if res.get("broken_links", 0) > 0:  # a run to failure: E and nu at its end mean nothing
        a.set_title(f"{summary.get('title', '')}: peak {abs(res['peak_stress']) / 1e6:.1f} MPa "
                    f"at {abs(res['strain_at_peak']):.2e}")
        a.axvline(1e6 * abs(res["strain_at_peak"]), color="gray", lw=0.6, ls=":")
    elif summary.get("test") == "shear":
        a.set_title(f"{summary.get('title', '')}: G = {res.get('shear_modulus', 0) / 1e9:.2f} GPa")
    else:
        a.set_title(f"{summary.get('title', '')}: E = {res.get('young_modulus', 0) / 1e9:.2f} GPa, "
                    f"nu = {res.get('poisson_ratio', 0):.3f}")
    t = [1e3 * x for x in col["time"]]
    b.plot(t, col["elastic_energy"], label="elastic")
    b.plot(t, col["kinetic_energy"], label="kinetic")
    b.plot(t, col["work"], "--", label="work of the zones")
    b.set_xlabel("time [ms]")
    b.set_ylabel("energy [J]")
    b.legend(loc="upper left")
    r = b.twinx()
    r.semilogy(t, [max(x, 1e-12) for x in col["kinetic_to_elastic"]], ":", color="gray")
    r.set_ylabel("kinetic / elastic (dotted)")
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(Path(sys.argv[1]))
