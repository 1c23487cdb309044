#!/usr/bin/env python3
"""A run spread over processes gives the bits of one process: sample 3
compressed to failure (its contacts, fracture and fragments), on 1 to 4
processes (3 and 4 oversubscribed on a 2-core machine) times 1 and 2
threads, must give the same series.csv, frames and summary.json result.
Also: too many processes for the DEs is one clear error, and a model that
does not run spread yet (FE parts) says so."""
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

root = pathlib.Path(__file__).resolve().parents[2]
demix = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else root / "build" / "demix"
mpirun = shutil.which("mpirun")
failures = []


def launch(processes, threads, scenario, out, *sets):
    cmd = [mpirun, "--oversubscribe", "--mca", "mpi_yield_when_idle", "1", "-np", str(processes)]
    if os.geteuid() == 0:
        cmd.insert(1, "--allow-run-as-root")
    cmd += [str(demix), "run", str(scenario), "-o", str(out)]
    for s in sets:
        cmd += ["--set", s]
    # Oversubscribed, idle threads must give their core away.
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="PASSIVE")
    return subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)


def digest(folder):
    h = {"series.csv": hashlib.md5((folder / "series.csv").read_bytes()).hexdigest()}
    frames = hashlib.md5()
    for f in sorted((folder / "frames").glob("*.vtu")):
        frames.update(f.read_bytes())
    h["frames"] = frames.hexdigest()
    result = json.loads((folder / "summary.json").read_text())["result"]
    h["result"] = hashlib.md5(json.dumps(result, sort_keys=True).encode()).hexdigest()
    return h


def main():
    if mpirun is None:
        print("mpirun missing: install openmpi-bin (scripts/install-deps.sh)")
        return 1
    scenario = root / "examples" / "09-compression-failure" / "scenario.toml"
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        first = None
        for processes in (1, 2, 3, 4):
            for threads in (1, 2):
                out = tmp / f"p{processes}t{threads}"
                r = launch(processes, threads, scenario, out, "output.frames=3")
                if r.returncode != 0:
                    failures.append(f"{processes} x {threads}: exit {r.returncode}: {r.stderr[-800:]}")
                    continue
                h = digest(out)
                print(f"{processes} processes x {threads} threads: series.csv {h['series.csv']}, "
                      f"frames {h['frames']}, result {h['result']}")
                if first is None:
                    first = h
                elif h != first:
                    failures.append(f"{processes} x {threads}: {h} differs from 1 x 1: {first}")
        # 377 DEs (one tet per edge): 6 processes would own fewer than 64 each.
        r = launch(6, 1, scenario, tmp / "too-many", "geometry.tets_per_edge=1")
        if (r.returncode != 2 or "377 DEs over 6 processes: each should own at least 64 DEs; run on at most 5"
                not in r.stderr or r.stderr.count("demix: error") != 1):
            failures.append(f"6 processes: expected one clear error (exit 2), got {r.returncode}: {r.stderr[-600:]}")
        fe = root / "tests" / "data" / "every_contributor.toml"
        r = launch(2, 1, fe, tmp / "fe")
        if r.returncode != 2 or "do not run spread" not in r.stderr:
            failures.append(f"FE parts on 2 processes: expected a clear refusal, got {r.returncode}: {r.stderr[-600:]}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
