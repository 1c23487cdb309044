#!/usr/bin/env python3
"""A parametric study from Python: the compressive strength sigma_c of
sample 3 against the local tensile strength T, with C0, xi and the elastic
parameters of the bundled calibration held fixed.

    PYTHONPATH=build/python /usr/bin/python3 examples/09-compression-failure/strength_against_t.py

Four compressions to failure of about 12 s each on 2 cores. Writes
results/09-compression-failure/strength-against-t.{csv,png}."""
import csv
import pathlib
import sys
import tempfile
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import demix

HERE = pathlib.Path(__file__).resolve().parent
OUT = HERE.parent.parent / "results" / "09-compression-failure"
T_VALUES = [4.0e6, 5.0e6, 5.8e6, 7.0e6]  # [Pa]; 5.8 MPa is the bundled calibration's


def scenario_without_calibration_file(folder):
    """sample 3 with the calibration's numbers written in, so that T can vary
    (a calibration file brings its own T along)."""
    cal = tomllib.loads((HERE / "calibration.toml").read_text())["material"]
    text = (HERE / "scenario.toml").read_text()
    lines = [l for l in text.splitlines() if not l.strip().startswith("calibration =")]
    path = pathlib.Path(folder) / "sample-3.toml"
    path.write_text("\n".join(lines) + "\n")
    return path, {
        "material.alpha": cal["alpha"],
        "material.beta": cal["beta"],
        "material.gamma": cal["gamma"],
        "material.cohesion": cal["cohesion"],
        "material.softening": cal["softening"],
    }


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path, fixed = scenario_without_calibration_file(tmp)
        for t in T_VALUES:
            s = demix.load_scenario(str(path), {**fixed, "material.tensile_strength": t})
            r = demix.run_lab_test(s)
            rows.append((t, -r["peak_stress"], r["strain_at_peak"], r["broken_links"], r["links"]))
            print(f"T = {t / 1e6:.1f} MPa -> sigma_c = {-r['peak_stress'] / 1e6:.2f} MPa "
                  f"at a strain of {-r['strain_at_peak']:.3g} ({r['broken_links']} of {r['links']} links broken)",
                  file=sys.stderr)
    with open(OUT / "strength-against-t.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["tensile_strength", "compressive_strength", "strain_at_peak", "broken_links", "links"])
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.plot([r[0] / 1e6 for r in rows], [r[1] / 1e6 for r in rows], "o-")
    ax.set_xlabel("local tensile strength T [MPa]")
    ax.set_ylabel("compressive strength $\\sigma_c$ [MPa]")
    ax.set_title(f"sample 3, C0 = {fixed['material.cohesion'] / 1e6:.1f} MPa, xi = {fixed['material.softening']:.2f}")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(OUT / "strength-against-t.png", dpi=150)
    print(f"demix: {OUT / 'strength-against-t.png'}", file=sys.stderr)


if __name__ == "__main__":
    main()
