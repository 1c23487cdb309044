#!/usr/bin/env python3
"""Tables and figures of the elastic consistency study (seed Tables 1-2, Figs. 5-6).

usage: plot_consistency.py STUDY_DIR   (holding calibration/, compression-N/, shear-N/)
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(p: Path):
    return json.loads((p / "summary.json").read_text()) if (p / "summary.json").exists() else None


def main(out: Path) -> None:
    cal = load(out / "calibration")
    E_t, nu_t = cal["young_modulus_target"], cal["poisson_ratio_target"]
    G_t = E_t / (2 * (1 + nu_t))
    rows, data = [], []
    for n in range(1, 10):
        c, s = load(out / f"compression-{n}"), load(out / f"shear-{n}")
        if not c:
            continue
        r = c["result"]
        E, nu = r["young_modulus"], r["poisson_ratio"]
        G_calc = E / (2 * (1 + nu))
        G_obs = s["result"]["shear_modulus"] if s else float("nan")
        data.append((n, E, nu, G_calc, G_obs))
        rows.append(
            f"| {n} | {r['particles']} | {r['links_per_particle']:.2f} | {E / 1e9:.2f} | {100 * abs(E - E_t) / E_t:.1f} | "
            f"{nu:.4f} | {100 * abs(nu - nu_t) / nu_t:.1f} | {G_calc / 1e9:.2f} | {100 * abs(G_calc - G_t) / G_t:.1f} | "
            f"{G_obs / 1e9:.2f} | {100 * abs(G_obs - G_t) / G_t:.1f} | {r['max_kinetic_to_elastic']:.1e} | "
            f"{r['steps']} | {c['timing']['run_seconds']:.1f} |")
    head = ("| sample | DEs | links/DE | E [GPa] | err E [%] | nu | err nu [%] | G from E, nu [GPa] | err [%] | "
            "G observed [GPa] | err [%] | max kinetic/elastic | steps | run [s] |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    text = (f"Parameters identified on sample 4: alpha = {cal['alpha']:.4f}, beta = gamma = {cal['beta']:.4f} "
            f"(targets E = {E_t / 1e9:g} GPa, nu = {nu_t:g}, G = E / (2 (1 + nu)) = {G_t / 1e9:.3f} GPa).\n\n"
            + head + "\n" + "\n".join(rows) + "\n")
    (out / "table.md").write_text(text)
    print(text)

    ns = [d[0] for d in data]
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    ax[0].plot(ns, [d[1] / 1e9 for d in data], "o-")
    ax[0].axhline(E_t / 1e9, ls="--", color="gray")
    ax[0].set_title("(a) Young's modulus")
    ax[0].set_ylabel("E [GPa]")
    ax[1].plot(ns, [d[2] for d in data], "o-")
    ax[1].axhline(nu_t, ls="--", color="gray")
    ax[1].set_title("(b) Poisson's ratio")
    ax[1].set_ylabel("nu [-]")
    ax[2].plot(ns, [d[3] / 1e9 for d in data], "o-", label="from E and nu")
    ax[2].plot(ns, [d[4] / 1e9 for d in data], "s-", label="observed (pure shear)")
    ax[2].axhline(G_t / 1e9, ls="--", color="gray", label="target")
    ax[2].set_title("shear modulus")
    ax[2].set_ylabel("G [GPa]")
    ax[2].legend()
    for a in ax:
        a.set_xlabel("sample (tetrahedra per edge)")
        a.axvline(4, color="red", lw=0.6, alpha=0.5)
    fig.tight_layout()
    fig.savefig(out / "consistency.png", dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(Path(sys.argv[1]))
