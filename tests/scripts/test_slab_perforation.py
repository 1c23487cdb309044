#!/usr/bin/env python3
"""The reduced slab (examples/15-slab-perforation/reduced.toml): the missile
perforates at 200 m/s, leaving at more than 10 m/s with nothing ahead of
it, and is stopped at 50 m/s: not through, less than 10 mm into the slab
and keeping under 5 % of its speed (it creeps on through the rubble); the
energy balance closes within 2 % in both. Runs build/demix twice, 1.2 ms
each (about a minute each on 2 cores), and scripts/plot_perforation.py."""
import json
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "15-slab-perforation"
DEMIX = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build" / "demix"


def scenario_at(speed: float, folder: pathlib.Path) -> pathlib.Path:
    """reduced.toml with the missile at `speed`, its relative paths made absolute."""
    text = (EXAMPLE / "reduced.toml").read_text()
    text, n = re.subn(r"velocity = \[0, 0, -135\]", f"velocity = [0, 0, -{speed:g}]", text)
    if n != 1:
        sys.exit("reduced.toml: the missile's velocity = [0, 0, -135] was not found once")
    text = re.sub(r'"(\.\./[^"]+)"', lambda m: '"' + str((EXAMPLE / m.group(1)).resolve()) + '"', text)
    path = folder / f"reduced-{speed:g}.toml"
    path.write_text(text)
    return path


def figures(speed: float, folder: pathlib.Path) -> dict:
    out = folder / f"run-{speed:g}"
    subprocess.run([str(DEMIX), "run", str(scenario_at(speed, folder)), "-o", str(out), "--set",
                    "loading.duration=1.2e-3", "--set", "output.frames=1", "--set", "output.samples=120"],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run([sys.executable, str(ROOT / "scripts" / "plot_perforation.py"), str(out), "--json",
                    str(out / "perforation.json")], check=True)
    return json.loads((out / "perforation.json").read_text())


failures = []
with tempfile.TemporaryDirectory() as tmp:
    fast, slow = figures(200, pathlib.Path(tmp)), figures(50, pathlib.Path(tmp))
if not (fast["perforated"] and fast["residual_speed"] > 10):
    failures.append(f"200 m/s: perforated {fast['perforated']}, residual {fast['residual_speed']:.1f} m/s")
if slow["perforated"] or slow["residual_speed"] > 0.05 * 50 or slow["travel"] > 0.01:
    failures.append(f"50 m/s: perforated {slow['perforated']}, residual {slow['residual_speed']:.1f} m/s, "
                    f"travel {1e3 * slow['travel']:.0f} mm")
for name, f in (("200 m/s", fast), ("50 m/s", slow)):
    if abs(f["energy"]["balance_error"]) > 0.02:
        failures.append(f"{name}: the energy balance misses {100 * f['energy']['balance_error']:.2f} %")
if failures:
    sys.exit("; ".join(failures))
print(f"slab perforation: 200 m/s perforates (residual {fast['residual_speed']:.1f} m/s), 50 m/s is stopped "
      f"(travel {1e3 * slow['travel']:.1f} mm)")
