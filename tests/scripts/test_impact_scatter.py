#!/usr/bin/env python3
"""scripts/impact_scatter.py on runs whose end is known: two that settle
with their bars at 24 and 28 mm (inside and outside 24 mm +-15 %), and one
whose bars still move 3 mm over the last 5 ms. The figures must leave the
third out: mean 26.0 mm, standard deviation 2.8 mm, 1 of 2 inside."""
import json
import pathlib
import subprocess
import sys
import tempfile

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "impact_scatter.py"


def write_run(folder: pathlib.Path, bars_at_end: float, creep: float, particles: int):
    """20 ms: the bars reach `bars_at_end` [m] by 10 ms, then move `creep` [m] over the last 10 ms."""
    folder.mkdir()
    lines = ["time,south_mid_uz,north_mid_uz,impactor_uz"]
    for k in range(201):
        t = k * 1e-4
        bars = bars_at_end * min(t / 1e-2, 1.0) + creep * max(t - 1e-2, 0.0) / 1e-2
        lines.append(f"{t:.6g},{-bars:.9g},{-bars:.9g},{-(bars + 0.01):.9g}")
    (folder / "series.csv").write_text("\n".join(lines) + "\n")
    parts = [{"name": "bottom_south", "broken_elements": 0}, {"name": "bottom_north", "broken_elements": 0}]
    (folder / "summary.json").write_text(json.dumps({"result": {"particles": particles, "fe_parts": parts}}))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        write_run(root / "a", 0.024, 0.0, 21000)
        write_run(root / "b", 0.028, 0.0, 21100)
        write_run(root / "c", 0.020, 0.006, 21200)  # 3 mm over the last 5 ms
        png = root / "scatter.png"
        out = subprocess.run([sys.executable, str(SCRIPT), "--out", str(png), f"a={root / 'a'}", f"b={root / 'b'}",
                              f"c={root / 'c'}"], capture_output=True, text=True)
        plotted = png.is_file() and png.stat().st_size > 0
    if out.returncode != 0:
        sys.exit(f"impact_scatter.py failed:\n{out.stderr}")
    if not plotted:
        sys.exit("impact_scatter.py --out wrote no plot")
    text = out.stdout
    expected = [
        "| a | 21,000 | 20.00 ms | 24.0 mm (0.00) | +0 % |",
        "| b | 21,100 | 20.00 ms | 28.0 mm (0.00) | +17 % |",
        "| c | 21,200 | 20.00 ms | 24.5 mm (3.00) | not settled |",
        "Over the 2 settled runs of 3:",
        "| residual deflection | 26.0 mm | 2.8 mm | 24.0 to 28.0 mm |",
        "1 of 2 settled runs within 24 mm +-15 %.",
    ]
    missing = [e for e in expected if e not in text]
    if missing:
        sys.exit("impact_scatter.py: expected\n  " + "\n  ".join(missing) + "\nin\n" + text)
    print("impact_scatter.py: the settled runs' mean, spread and band as computed by hand")


if __name__ == "__main__":
    main()
