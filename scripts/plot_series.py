#!/usr/bin/env python3
"""Table and rosette grid of the sample series (seed Fig. 4).

usage: plot_series.py SERIES_DIR   (holding sample-1 ... sample-9)
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from rosette import draw_rosette  # noqa: E402


def main(out: Path) -> None:
    samples = sorted((p for p in out.glob("sample-*") if (p / "summary.json").exists()),
                     key=lambda p: int(p.name.split("-")[1]))
    rows = []
    summaries = []
    for p in samples:
        s = json.loads((p / "summary.json").read_text())
        m = s["metrics"]
        summaries.append((p.name.split("-")[1], m))
        an = [r["anisotropy"] for r in m["rosettes"]]
        bv = [r["bin_variation"] for r in m["rosettes"]]
        rows.append(f"| {p.name.split('-')[1]} | {s['mesh']['tets']} | {m['count']} | "
                    f"{1e3 * s['padding']['rmin']:.2f}-{1e3 * s['padding']['rmax']:.2f} | "
                    f"{m['solid_fraction']:.3f} | "
                    f"{m['probe_solid_fraction']:.3f} | " .replace("-1.000", "n/a") +
                    f"{m['coordination']:.2f} | {m['contact_coordination']:.2f} | "
                    + " | ".join(f"{a:.3f}" for a in an) + " | "
                    + " | ".join(f"{b:.2f}" for b in bv) + " |")
    head = ("| sample | tets | DEs | R [mm] | solid fraction | probe solid fraction | "
            "coordination (1.2) | contacts | anisotropy XY | YZ | XZ | bin variation XY | YZ | XZ |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    (out / "table.md").write_text(head + "\n" + "\n".join(rows) + "\n")
    print(head)
    print("\n".join(rows))

    fig, axes = plt.subplots(3, len(summaries), subplot_kw={"projection": "polar"},
                             figsize=(2.0 * len(summaries), 6.4))
    for col, (name, m) in enumerate(summaries):
        for row, r in enumerate(m["rosettes"]):
            ax = axes[row][col]
            draw_rosette(ax, r["bin_count"], linewidth=0.4)
            ax.set_xticklabels([])
            if row == 0:
                ax.set_title(f"sample {name}\n{m['count']} DEs", fontsize=9)
            if col == 0:
                ax.set_ylabel(r["plane"], labelpad=18)
            ax.text(0.5, -0.12, f"{r['anisotropy']:.3f}", transform=ax.transAxes, ha="center", fontsize=8)
    fig.suptitle("Link orientations per plane (number: fabric anisotropy)")
    fig.tight_layout()
    fig.savefig(out / "series.png", dpi=75)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(Path(sys.argv[1]))
