#!/usr/bin/env python3
"""Damage map of a `demix run` frame: DEs near the mid-plane z = Z, coloured
by damage (share of broken links), in the x-y plane.

usage: plot_damage.py RESULT_DIR Z OUT.png [FRAME]   (last frame by default; lengths in m)
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader  # noqa: E402


def main(result: Path, z0: float, out: Path, frame: str | None) -> None:
    frames = sorted((result / "frames").glob("spheres_*.vtu"))
    path = result / "frames" / f"spheres_{int(frame):05d}.vtu" if frame else frames[-1]
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    g = r.GetOutput()
    x = vtk_to_numpy(g.GetPoints().GetData())
    pd = g.GetPointData()
    radius = vtk_to_numpy(pd.GetArray("radius"))
    damage = vtk_to_numpy(pd.GetArray("damage"))
    near = abs(x[:, 2] - z0) < radius
    fig, ax = plt.subplots(figsize=(6, 6))
    sc = ax.scatter(1e3 * x[near, 0], 1e3 * x[near, 1], s=(2e3 * radius[near]) ** 2 * 0.8, c=damage[near],
                    cmap="inferno_r", vmin=0, vmax=1, edgecolors="none")
    fig.colorbar(sc, ax=ax, label="damage (share of broken links)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"{path.name}: DEs cut by z = {1e3 * z0:g} mm")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    main(Path(sys.argv[1]), float(sys.argv[2]), Path(sys.argv[3]), sys.argv[4] if len(sys.argv) == 5 else None)
