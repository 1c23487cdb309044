#!/usr/bin/env python3
"""scripts/plot_impact.py's energy balance on a run whose energies are known:
an impactor that brings 3,500 J, of which 100 J go into fracture and 40 J
into friction before the first sample is written. The balance must start
from the 3,500 J (not from the 3,360 J the first sample still holds as
kinetic energy) and close: nothing left unaccounted for."""
import pathlib
import subprocess
import sys
import tempfile

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "plot_impact.py"


def write_run(folder: pathlib.Path):
    """20 ms: the kinetic energy falls from 3,360 J at the first sample to 0,
    linearly, all of it into fracture (a third) and friction (two thirds);
    gravity works 10 J over the run, which the friction takes as well."""
    folder.mkdir()
    lines = ["time,impactor_fz,south_mid_uz,north_mid_uz,impactor_uz,kinetic_energy,elastic_energy,work,"
             "fracture_energy,friction_energy"]
    for k in range(201):
        t = 5e-5 + k * 1e-4
        s = k / 200
        kinetic = 3360 * (1 - s)
        work = 10 * s
        fracture = 100 + 3360 * s / 3
        friction = 40 + 3360 * s * 2 / 3 + work
        bars = 0.024 * min(2 * s, 1.0)
        lines.append(f"{t:.6g},{1e5 * (1 - s):.6g},{-bars:.9g},{-bars:.9g},{-(bars + 0.01):.9g},"
                     f"{kinetic:.9g},0,{work:.9g},{fracture:.9g},{friction:.9g}")
    (folder / "series.csv").write_text("\n".join(lines) + "\n")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        run = pathlib.Path(tmp) / "run"
        write_run(run)
        out = subprocess.run([sys.executable, str(SCRIPT), str(run)], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"plot_impact.py failed:\n{out.stderr}")
    expected = ["energy: brought 3500 J + work 10 J", "not accounted for 0 J (0.0 % of what was brought)",
                "residual deflection 24.0 mm"]
    missing = [e for e in expected if e not in out.stdout]
    if missing:
        sys.exit("plot_impact.py: expected\n  " + "\n  ".join(missing) + "\nin\n" + out.stdout)
    print("plot_impact.py: the balance starts from the energy brought at t = 0 and closes")


if __name__ == "__main__":
    main()
