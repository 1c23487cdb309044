#!/usr/bin/env python3
"""Plots of a padded assembly from its summary.json (seed Figs. 2 and 4).

usage: plot_packing.py RESULT_DIR
writes RESULT_DIR/radius_histogram.png and RESULT_DIR/rosettes.png
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from rosette import draw_rosette  # noqa: E402


def main(out: Path) -> None:
    summary = json.loads((out / "summary.json").read_text())
    m = summary["metrics"]
    title = summary.get("title") or summary.get("scenario", "")

    edges = [e * 1e3 for e in m["radius_histogram"]["edges"]]
    counts = m["radius_histogram"]["count"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.bar(edges[:-1], counts, width=[b - a for a, b in zip(edges[:-1], edges[1:])], align="edge",
           edgecolor="black", color="#7fa7d9")
    ax.set_xlabel("radius [mm]")
    ax.set_ylabel("number of DEs")
    ax.set_title(f"{title}: {m['count']} DEs, solid fraction {m['solid_fraction']:.3f}")
    fig.tight_layout()
    fig.savefig(out / "radius_histogram.png", dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, subplot_kw={"projection": "polar"}, figsize=(12, 4.4))
    for ax, r in zip(axes, m["rosettes"]):
        draw_rosette(ax, r["bin_count"])
        ax.set_title(f"{r['plane']}: anisotropy {r['anisotropy']:.3f}", pad=12)
    fig.suptitle(f"{title}: link orientations at {m['interaction_range']} x (R_I + R_J), "
                 f"{m['links']} links")
    fig.tight_layout()
    fig.savefig(out / "rosettes.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(Path(sys.argv[1]))
