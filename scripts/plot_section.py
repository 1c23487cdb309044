#!/usr/bin/env python3
"""Section of a padded assembly by a plane z = Z: the circles the spheres cut.

usage: plot_section.py RESULT_DIR Z XMIN XMAX YMIN YMAX OUT.png   (lengths in m)
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def main(result: Path, z0: float, x0: float, x1: float, y0: float, y1: float, out: Path) -> None:
    lines = (result / "assembly.dea").read_text().splitlines()
    fig, ax = plt.subplots(figsize=(6, 6 * (y1 - y0) / (x1 - x0)))
    for line in lines[3:]:
        x, y, z, r, _ = (float(v) for v in line.split())
        if abs(z - z0) < r and x0 - r < x < x1 + r and y0 - r < y < y1 + r:
            rr = (r * r - (z - z0) ** 2) ** 0.5
            ax.add_patch(Circle((1e3 * x, 1e3 * y), 1e3 * rr, fc="#7fa7d9", ec="black", lw=0.3))
    ax.set_xlim(1e3 * x0, 1e3 * x1)
    ax.set_ylim(1e3 * y0, 1e3 * y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"section z = {1e3 * z0:g} mm")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 8:
        sys.exit(__doc__)
    main(Path(sys.argv[1]), *(float(v) for v in sys.argv[2:7]), Path(sys.argv[7]))
