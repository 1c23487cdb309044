#!/usr/bin/env python3
"""Tensile strength and split of a Brazilian run (`demix run` of
examples/08-brazilian-test/fe-strips.toml or scenario.toml).

sigma_t = 2 P / (pi d L), P the peak of the mean of the two loading forces
(press drives or platens) sampled in series.csv; the kinetic-to-elastic
energy ratio at that peak says how quasi-static the run was. The split: the
fragments of the last frame (groups of DEs joined by intact links), first
as they are, then without the DEs within `band` of the loading lines (the
crushed contact rows, which keep the halves joined under the strips), and
without the DEs whose damage is 0.5 or more (the crack faces), with the
side and the extent along z of each of those pieces; the core fragments
demix finds (`core_fragment`: the fragments of the 3-core, left once the
chains of DEs that turn like pin joints on one or two links are peeled
off, docs/fracture.md), with where each lies; and the opening of the
vertical crack along the length: in slices of z, the
mean x displacement of the DEs with x > 2 cm minus that of those with
x < -2 cm. The opening says whether the halves came apart even where a few
DEs on the crack faces, their links turning like pin joints, still join
them in the link graph.

usage: brazilian_split.py RUN_DIR [DIAMETER LENGTH BAND]   (defaults 0.16 0.32 0.01 m)
writes RUN_DIR/brazilian.json and RUN_DIR/split.png (the DEs of the last
frame where they are, coloured by core fragment: the two largest in colour,
the rest grey; a slice at mid-length and a view along the press) and prints
one line.
"""
import csv
import glob
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def components(n, ends, broken, keep):
    """Root of each DE's group of DEs joined by intact links among the kept DEs."""
    parent = np.arange(n)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for (i, j), b in zip(ends, broken):
        if b or not (keep[i] and keep[j]):
            continue
        ri, rj = find(i), find(j)
        if ri != rj:
            parent[ri] = rj
    return np.array([find(i) for i in range(n)])


def largest_fragments(n, ends, broken, keep, count=4):
    roots = components(n, ends, broken, keep)[keep]
    return sorted(np.unique(roots, return_counts=True)[1].tolist(), reverse=True)[:count]


def pieces(roots, keep, x0, count=4):
    """The largest groups with where they lie: the side of the split (mean x) and their extent along z."""
    ids, sizes = np.unique(roots[keep], return_counts=True)
    found = []
    for r in ids[np.argsort(-sizes, kind="stable")][:count]:
        m = keep & (roots == r)
        found.append({"particles": int(m.sum()), "side": "x > 0" if x0[m, 0].mean() > 0 else "x < 0",
                      "z_range": [float(x0[m, 2].min()), float(x0[m, 2].max())]})
    return found


def draw_split(s, length: float, png: Path) -> None:
    """The two largest core fragments (demix's ids, 0 and 1) in colour."""
    pd = s.GetPointData()
    x = vtk_to_numpy(s.GetPoints().GetData())
    radius = vtk_to_numpy(pd.GetArray("radius"))
    ids = vtk_to_numpy(pd.GetArray("core_fragment"))
    counts = np.bincount(ids[ids >= 0], minlength=2)
    colour = np.where(ids == 0, 0, np.where(ids == 1, 1, 2))
    palette = np.array([[0.12, 0.47, 0.71], [1.0, 0.5, 0.05], [0.7, 0.7, 0.7]])
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), gridspec_kw={"width_ratios": [1, 1.6]})
    mid = np.abs(x[:, 2] - 0.5 * length) < radius
    for ax, m, (a, b), title in ((axes[0], mid, (0, 1), "slice at mid-length"),
                                 (axes[1], np.ones(len(x), bool), (2, 0), "all DEs, seen along the press")):
        order = np.argsort(x[m, 1]) if a == 2 else slice(None)  # the top of the cylinder drawn last
        ax.scatter(1e3 * x[m, a][order], 1e3 * x[m, b][order], s=(2e3 * radius[m][order]) ** 2 * 0.25,
                   c=palette[colour[m][order]], linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{'xyz'[a]} [mm]")
        ax.set_ylabel(f"{'xyz'[b]} [mm]")
        ax.set_title(title)
    fig.suptitle(f"core fragments of the last frame: {counts[0]} and {counts[1]} DEs in colour, "
                 f"{int((colour == 2).sum())} others grey")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(out: Path, d: float, length: float, band: float) -> None:
    with open(out / "series.csv") as f:
        rows = list(csv.DictReader(f))
    forces = [k[:-3] for k in rows[0] if k.endswith("_fy")]
    if len(forces) < 2:
        raise SystemExit(f"{out}/series.csv: expected two loading forces along y")
    mean = [0.5 * sum(abs(float(r[f"{n}_fy"])) for n in forces[:2]) for r in rows]
    k = max(range(len(rows)), key=lambda i: mean[i])
    elastic = float(rows[k]["elastic_energy"])
    result = {
        "peak_force": mean[k],
        "peak_time": float(rows[k]["time"]),
        "tensile_strength": 2 * mean[k] / (math.pi * d * length),
        "kinetic_to_elastic_at_peak": float(rows[k]["kinetic_energy"]) / elastic if elastic > 0 else None,
    }
    frames = sorted(glob.glob(str(out / "frames" / "spheres_*.vtu")))
    if frames:
        s = read(frames[-1])
        links = read(frames[-1].replace("spheres_", "links_"))
        x0 = vtk_to_numpy(s.GetPoints().GetData()) - vtk_to_numpy(s.GetPointData().GetArray("displacement"))
        ends = vtk_to_numpy(links.GetCells().GetData()).reshape(-1, 3)[:, 1:]
        broken = vtk_to_numpy(links.GetCellData().GetArray("broken"))
        n = len(x0)
        result["fragments"] = largest_fragments(n, ends, broken, np.ones(n, bool))
        inner = np.abs(x0[:, 1]) < 0.5 * d - band
        result["fragments_without_contact_rows"] = largest_fragments(n, ends, broken, inner)
        result["contact_band"] = band
        damage = vtk_to_numpy(s.GetPointData().GetArray("damage"))
        result["fragments_without_crack_faces"] = largest_fragments(n, ends, broken, damage < 0.5)
        core = vtk_to_numpy(s.GetPointData().GetArray("core_fragment"))
        result["core_fragments"] = np.bincount(core[core >= 0]).tolist()[:4]
        # Where each piece lies says whether a half broke across, and where along its length.
        result["core_pieces"] = pieces(core, core >= 0, x0)
        result["pieces_without_crack_faces"] = pieces(components(n, ends, broken, damage < 0.5), damage < 0.5, x0)
        ux = vtk_to_numpy(s.GetPointData().GetArray("displacement"))[:, 0]
        slices = np.linspace(0, length, 9)
        opening = []
        for lo, hi in zip(slices[:-1], slices[1:]):
            m = (x0[:, 2] >= lo) & (x0[:, 2] < hi)
            right, left = m & (x0[:, 0] > 0.02), m & (x0[:, 0] < -0.02)
            if right.any() and left.any():
                opening.append(float(ux[right].mean() - ux[left].mean()))
        result["crack_opening_along_length"] = opening
        draw_split(s, length, out / "split.png")
    (out / "brazilian.json").write_text(json.dumps(result, indent=2) + "\n")
    print(f"sigma_t = {1e-6 * result['tensile_strength']:.2f} MPa (P = {1e-3 * mean[k]:.0f} kN at "
          f"{1e3 * result['peak_time']:.1f} ms, kinetic/elastic {result['kinetic_to_elastic_at_peak']:.3f}); "
          f"fragments {result.get('fragments')}, without the contact rows {result.get('fragments_without_contact_rows')}, "
          f"without the crack faces {result.get('fragments_without_crack_faces')}, "
          f"core fragments {result.get('core_fragments')}"
          + (f"; crack opening along the length {1e3 * min(result['crack_opening_along_length']):.1f} to "
             f"{1e3 * max(result['crack_opening_along_length']):.1f} mm" if result.get("crack_opening_along_length") else ""))


if __name__ == "__main__":
    args = sys.argv[1:]
    main(Path(args[0]), *(float(a) for a in args[1:4])) if len(args) == 4 else main(Path(args[0]), 0.16, 0.32, 0.01)
