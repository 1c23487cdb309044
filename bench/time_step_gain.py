#!/usr/bin/env python3
"""The DEs' critical step of the bundled scenarios, from the springs'
largest eigenfrequency (dem.time_step_bound = "spectral") against the
bound per DE ("gershgorin", the default): the ratio is how many times
fewer steps a run would take at the same safety. Each scenario is built and run for a few steps only.

    bench/time_step_gain.py [--demix build/demix] [--full] [-o DIR]

--full adds the slab at mesh 1 (581,329 DEs: about 3 minutes). Prints a
Markdown table; the last column is the wall time of each few-step run
(packing and set-up included): their difference is what the estimate costs."""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Scenarios whose run.sh identifies the concrete first take the bundled
# compression calibration: the step's ratio hardly depends on it.
CAL = ["--set", 'material.calibration="%s"' % (ROOT / "examples/09-compression-failure/calibration.toml")]
CASES = [
    ("compression failure, sample 3", "examples/09-compression-failure/scenario.toml", []),
    ("Brazilian test", "examples/08-brazilian-test/scenario.toml", CAL),
    ("Nooru-Mohamed 4c", "examples/10-nooru-mohamed/scenario.toml", CAL),
    ("pull-out HA12", "examples/11-pull-out/ha12.toml", CAL),
    ("tie in tension", "examples/12-tie/tie.toml", CAL),
    ("RC beam impact, mesh 1", "examples/13-beam-impact/impact.toml", []),
    ("slab perforation, 0.4 scale", "examples/15-slab-perforation/reduced.toml", []),
]
FULL = [("slab perforation, mesh 1", "examples/15-slab-perforation/slab.toml", [])]


def run(demix, scenario, bound, out, extra):
    cmd = [demix, "--quiet", "run", str(ROOT / scenario), "-o", str(out), "--set", "loading.duration=2e-6",
           "--set", f'dem.time_step_bound="{bound}"', "--set", "output.vtk=false", "--set", "output.plots=false",
           *extra]
    began = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{scenario} ({bound}): demix exited {r.returncode}: {r.stderr.strip()[-400:]}")
    result = json.loads((out / "summary.json").read_text())["result"]
    return result, time.monotonic() - began


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--demix", default=str(ROOT / "build/demix"))
    ap.add_argument("--full", action="store_true")
    ap.add_argument("-o", "--output", help="keep the runs here (default: a temporary folder)")
    a = ap.parse_args()
    base = pathlib.Path(a.output) if a.output else pathlib.Path(tempfile.mkdtemp(prefix="time-step-gain-"))
    print("| scenario | DEs | Gershgorin [s] | spectral [s] | ratio | set by (spectral) | run: Gershgorin, spectral [s] |")
    print("|---|---|---|---|---|---|---|")
    for k, (name, scenario, extra) in enumerate(CASES + (FULL if a.full else [])):
        g, tg = run(a.demix, scenario, "gershgorin", base / f"{k}-gershgorin", extra)
        s, took = run(a.demix, scenario, "spectral", base / f"{k}-spectral", extra)
        gc, sc = g["critical_time_step"], s["critical_time_step"]
        print(f"| {name} | {s['particles']:,} | {gc:.3e} | {sc:.3e} | {sc / gc:.2f} | {s['time_step_limited_by']} "
              f"| {tg:.1f}, {took:.1f} |", flush=True)


if __name__ == "__main__":
    main()
