#!/usr/bin/env python3
"""Radius histograms of packings side by side, from their summary.json
(`demix pack`), with the DE count each gives against a target count.

    plot_radius_histograms.py OUT.png LABEL=PACK_DIR[:TARGET] ...

Packings that share a label prefix before '/' go in one panel, e.g.
"mesh 1/greedy=results/m1-greedy:24677" "mesh 1/regular=results/m1-regular:24677".
Counts are per bin width (DEs per mm), so bins of several packings compare."""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    panels = {}
    for arg in sys.argv[2:]:
        label, _, where = arg.partition("=")
        folder, _, target = where.partition(":")
        panel, _, name = label.rpartition("/")
        s = json.load(open(pathlib.Path(folder) / "summary.json"))
        m = s["metrics"]
        panels.setdefault(panel, []).append((name, m, int(target) if target else None))
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4), squeeze=False)
    for ax, (panel, packs) in zip(axes[0], panels.items()):
        target = None
        for name, m, t in packs:
            h = m["radius_histogram"]
            edges = [e * 1e3 for e in h["edges"]]
            width = edges[1] - edges[0]
            density = [c / width for c in h["count"]]
            ax.stairs(density, edges, label=f"{name}: {m['count']:,} DEs, solid fraction {m['solid_fraction']:.3f}")
            target = t or target
            line = f"{panel} {name}: {m['count']} DEs, solid fraction {m['solid_fraction']:.3f}"
            if t:
                line += f", {100 * (m['count'] / t - 1):+.1f} % against {t}"
            print(line)
        ax.set_xlabel("radius [mm]")
        ax.set_ylabel("DEs per mm of radius")
        ax.set_title(panel + (f" (target {target:,} DEs)" if target else ""))
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
