#!/usr/bin/env python3
"""The angle of the shear plug's cracks under an impactor (seed Figs. 25 and
27), one number per side, from the damage of a `demix run` frame.

    plug_angle.py RESULT_DIR [--frame N] [--centre 0.65] [--threshold 0.5]
                  [--bins 8] [--out PLOT.png]

The DEs are placed where they started (so that the plug's pieces that fly
off stay where they belong) and binned by depth z and by distance from the
impact axis x = centre, over the whole width. In each depth bin and on
each side, the plug's edge is the outer side of the farthest ring (about
two DE diameters wide) from the axis whose mean damage (share of broken
links) reaches the threshold, searched out to --half-span (keep it inside
the supports, whose own damage is not the plug's). A straight line through the edges
of all depth bins gives the crack on that side; its angle is measured from
the beam's axis (90 deg: a vertical crack, 45 deg: the classic cone).
Prints the angle per side, the edge per depth, and the fit's residual,
and draws the damage in the x-z plane with the two lines when --out is
given. Depth bins with no damaged ring, or damaged out to the span searched,
are left out (and said so)."""
import argparse
import pathlib
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader


def frame_file(result: pathlib.Path, kind: str, frame=None) -> pathlib.Path:
    """frames/<kind>_NNNNN.vtu of a run: frame N, or the last one."""
    frames = sorted((result / "frames").glob(f"{kind}_*.vtu"))
    if not frames:
        sys.exit(f"{result}/frames: no {kind}_*.vtu frame (was the run made with output.frames > 0?)")
    path = result / "frames" / f"{kind}_{int(frame):05d}.vtu" if frame is not None else frames[-1]
    if not path.is_file():
        sys.exit(f"{path}: no such frame")
    return path


def read_frame(result: pathlib.Path, frame):
    path = frame_file(result, "spheres", frame)
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    g = r.GetOutput()
    pd = g.GetPointData()
    for name in ("radius", "damage", "displacement"):
        if not pd.HasArray(name):
            sys.exit(f"{path}: no point array '{name}'")
    u = vtk_to_numpy(pd.GetArray("displacement"))
    x0 = vtk_to_numpy(g.GetPoints().GetData()) - u
    return path, x0, vtk_to_numpy(pd.GetArray("radius")), vtk_to_numpy(pd.GetArray("damage"))


def plug_edges(x0, radius, damage, centre, threshold, bins, half_span):
    """Per side (-1 west, +1 east): a list of (z, distance of the edge from the axis) or (z, None)."""
    z_lo, z_hi = x0[:, 2].min(), x0[:, 2].max()
    dz = (z_hi - z_lo) / bins
    dr = 4 * float(np.median(radius))  # about two DE diameters
    edges = {-1: [], +1: []}
    for b in range(bins):
        zc = z_lo + (b + 0.5) * dz
        in_bin = abs(x0[:, 2] - zc) <= 0.5 * dz
        for side in (-1, +1):
            r = side * (x0[:, 0] - centre)
            sel = in_bin & (r >= 0) & (r <= half_span)
            edge, steps = None, int(half_span / dr)
            for s in range(steps):
                ring = sel & (r >= s * dr) & (r < (s + 1) * dr)
                if ring.sum() >= 3 and damage[ring].mean() >= threshold:
                    edge = (s + 1) * dr  # the outer side of the outermost damaged ring
            edges[side].append((zc, edge if edge is None or edge < steps * dr else float("inf")))
    return edges


THRESHOLD, BINS, HALF_SPAN = 0.5, 8, 0.3  # the defaults of the command line


def measured(edges, side):
    """The (z, edge) of a side's depth bins that have an edge inside the span."""
    return [(z, r) for z, r in edges[side] if r is not None and r != float("inf")]


def fit(points):
    """Least squares r = a + b z; the crack's angle from the beam's axis."""
    z = np.array([p[0] for p in points])
    r = np.array([p[1] for p in points])
    b, a = np.polyfit(z, r, 1)
    residual = float(np.sqrt(np.mean((a + b * z - r) ** 2)))
    angle = float(np.degrees(np.arctan2(1.0, abs(b))))  # |dz/dr|: 90 deg when b = 0
    return a, b, angle, residual


def crack_angles(result: pathlib.Path, centre: float):
    """The angle of the plug's cracks west and east [deg] in a run's last
    frame, with this script's defaults; nan for a side with too few edges,
    and for both when the run wrote no frame."""
    try:
        _, x0, radius, damage = read_frame(result, None)
    except SystemExit:
        return [float("nan"), float("nan")]
    edges = plug_edges(x0, radius, damage, centre, THRESHOLD, BINS, HALF_SPAN)
    angles = []
    for side in (-1, +1):
        found = measured(edges, side)
        angles.append(fit(found)[2] if len(found) >= 3 else float("nan"))
    return angles


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--frame", type=int, default=None, help="frame number (the last by default)")
    p.add_argument("--centre", type=float, default=0.65, help="x of the impact axis [m]")
    p.add_argument("--threshold", type=float, default=THRESHOLD, help="damage below which a DE is outside the plug")
    p.add_argument("--bins", type=int, default=BINS, help="depth bins over the beam's height")
    p.add_argument("--half-span", type=float, default=HALF_SPAN, help="farthest distance from the axis searched: keep it inside the supports [m]")
    p.add_argument("--out", type=pathlib.Path, default=None, help="draw the damage and the cracks in this PNG")
    a = p.parse_args()
    path, x0, radius, damage = read_frame(pathlib.Path(a.dir), a.frame)
    edges = plug_edges(x0, radius, damage, a.centre, a.threshold, a.bins, a.half_span)
    print(f"{path}: damage threshold {a.threshold}, {a.bins} depth bins")
    lines = {}
    for side, name in ((-1, "west"), (+1, "east")):
        found = measured(edges, side)
        print(f"  {name}: edge at " + ", ".join(f"z {1e3 * z:.0f} mm: {1e3 * r:.0f} mm" for z, r in found))
        for what, test in (("no damage", lambda r: r is None), ("damaged out to the span searched", lambda r: r == float("inf"))):
            left = [z for z, r in edges[side] if test(r)]
            if left:
                print(f"  {name}: {what} at z = " + ", ".join(f"{1e3 * z:.0f}" for z in left) + " mm (left out)")
        if len(found) < 3:
            print(f"  {name}: fewer than 3 depths with an edge: no angle")
            continue
        a0, b0, angle, residual = fit(found)
        lines[side] = (a0, b0, [z for z, _ in found])
        print(f"  {name}: crack at {angle:.0f} deg from the beam's axis "
              f"(edge widens by {1e3 * abs(b0) * 0.1:.0f} mm per 100 mm of depth, fit residual {1e3 * residual:.1f} mm)")
    if a.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(10, 2.6))
        order = np.argsort(x0[:, 1])  # the front face on top
        sc = ax.scatter(1e3 * x0[order, 0], 1e3 * x0[order, 2], c=damage[order], s=(1e3 * radius[order]) ** 2 * 0.3,
                        cmap="inferno_r", vmin=0, vmax=1)
        for side, (a0, b0, zs) in lines.items():
            zz = np.array([min(zs), max(zs)])
            ax.plot(1e3 * (a.centre + side * (a0 + b0 * zz)), 1e3 * zz, "c-", lw=2)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm] (where the DEs started)")
        ax.set_ylabel("z [mm]")
        fig.colorbar(sc, ax=ax, label="damage")
        fig.tight_layout()
        fig.savefig(a.out, dpi=130)
        print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
