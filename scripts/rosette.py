"""Drawing a rosette of link orientations (shared by the plotting scripts)."""
import math


def draw_rosette(ax, bins, linewidth=1.0):
    """Bars of the per-bin share of links over [0, 180) deg on a polar axis.
    Links have no sense, so each half-plane bin is drawn twice."""
    n = len(bins)
    width = math.pi / n
    total = max(1, sum(bins))
    ax.bar([k * width for k in range(2 * n)], [v / total for v in bins + bins], width=width, align="edge",
           color="#d98f7f", edgecolor="black", linewidth=linewidth)
    ax.set_yticklabels([])
