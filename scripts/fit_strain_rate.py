#!/usr/bin/env python3
"""Fit the strain-rate law (docs/fracture.md) so that a DE sample's
macroscopic dynamic increase factor (DIF) follows the CEB-FIP curves in
tension and in compression (REFERENCE.md sec. 8), as the seed does after
Hentz (2003).

    fit_strain_rate.py [SCENARIO] [-o DIR] [--demix build/demix]

SCENARIO (default examples/13-beam-impact/strain-rate.toml) is a prism whose
end zones `bottom` and `top` move apart at +-0.01 m/s. For each macroscopic
rate the script writes a copy with the zones' velocities set to give that
rate (2 v / L), in tension and in compression, and runs it with demix:
first with the law off (the DIF that inertia alone gives), then for each
candidate slope. The static strengths are those of the slowest runs with
the law off. The law's threshold and break rate are fixed at the CEB
curves' own (the reference rate 1e-5 /s between tension's 3e-6 and
compression's 3e-5, and 30 /s where CEB turns to the 1/3 power); the slope
below the break is chosen on a grid for the least RMS of log(DIF /
DIF_CEB) over the tension runs. Compression is shown, not fitted: from
10 /s on, the prism's inertia alone gives more than CEB's increase (the
lateral confinement of a fast-loaded sample, which Hentz et al. (2004) also
found), so one law for T and C0 cannot follow both. Above 30 /s a 0.2 m prism is no longer loaded
evenly, so the slope there is CEB's 1/3, not fitted. Writes DIR/dif.csv (every run), DIR/fit.toml (the four
material.strain_rate_* keys) and DIR/dif.png (the fit, Fig. of
docs/validation.md). Runs without a shell; about 10 minutes on 2 cores."""
import argparse
import csv
import json
import math
import pathlib
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = pathlib.Path(__file__).resolve().parent.parent
THRESHOLD, BREAK, FILTER = 1e-5, 30.0, 0.01
# Rates at which the prism is still loaded about evenly: the end slabs' wave
# stress rho c v stays under half the strength, and the peak comes after a
# few P-wave transits. Faster, the peak is the wave's, not the concrete's.
TENSION_RATES = [0.1, 1.0, 3.0]
COMPRESSION_RATES = [1.0, 10.0, 30.0]
SLOW = {"tension": 0.01, "compression": 0.1}  # the static reference runs
LOW_SLOPES = [0.02, 0.025, 0.03, 0.035, 0.04, 0.045]
HIGH_SLOPES = [1 / 3]  # above 30 /s: CEB's own power, not resolved by these tests


def ceb(rate, kind, fcm=33e6):
    """CEB-FIP MC90 DIF of the tensile or compressive strength."""
    if kind == "tension":
        d = 1 / (10 + 6 * fcm / 10e6)
        r0, beta = 3e-6, 10 ** (7.112 * d - 2.33)
        return (rate / r0) ** (1.016 * d) if rate <= 30 else beta * (rate / r0) ** (1 / 3)
    a = 1 / (5 + 9 * fcm / 10e6)
    r0, gamma = 30e-6, 10 ** (6.156 * a - 2)
    return (rate / r0) ** (1.026 * a) if rate <= 30 else gamma * (rate / r0) ** (1 / 3)


def law_dif(rate, s1, s2):
    if rate <= THRESHOLD:
        return 1.0
    return math.exp(s1 * math.log(min(rate, BREAK) / THRESHOLD) + s2 * math.log(max(rate, BREAK) / BREAK))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scenario", nargs="?", default=str(ROOT / "examples/13-beam-impact/strain-rate.toml"))
    p.add_argument("-o", "--out", default=str(ROOT / "results/13-beam-impact/strain-rate"))
    p.add_argument("--demix", default=str(ROOT / "build/demix"))
    args = p.parse_args()
    scenario = pathlib.Path(args.scenario).resolve()
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    text = scenario.read_text()
    length = float(re.search(r"size = \[[^,]+,[^,]+,\s*([0-9.eE+-]+)\]", text).group(1))
    cal = re.search(r'calibration = "([^"]+)"', text)
    overrides = []
    if cal:
        overrides = ["--set", f'material.calibration="{(scenario.parent / cal.group(1)).resolve()}"']
    for line in ("velocity = [0, 0, -0.01]", "velocity = [0, 0, 0.01]", "ramp = 1e-5"):
        if line not in text:
            sys.exit(f"{scenario}: expected the zones' line '{line}'")

    def run(kind, rate, slopes):
        name = f"{kind}-{rate:g}" + (f"-s{slopes[0]:g}-{slopes[1]:g}" if slopes else "-off")
        folder = out / "runs" / name
        summary = folder / "summary.json"
        if not summary.exists():
            v = 0.5 * rate * length * (1 if kind == "tension" else -1)
            copy = out / "runs" / f"{name}.toml"
            copy.parent.mkdir(parents=True, exist_ok=True)
            peak_strain = 3e-4 if kind == "tension" else 5e-3
            ramp = 0.1 * peak_strain / rate  # a gentle start: no wave front of the full rho c v
            copy.write_text(text.replace("velocity = [0, 0, -0.01]", f"velocity = [0, 0, {-v!r}]")
                            .replace("velocity = [0, 0, 0.01]", f"velocity = [0, 0, {v!r}]")
                            .replace("ramp = 1e-5", f"ramp = {ramp!r}"))
            cmd = [args.demix, "run", str(copy), "-o", str(folder), "--set",
                   f"loading.duration={3 * peak_strain / rate + 2e-4!r}"] + overrides
            if slopes:
                cmd += ["--set", f"material.strain_rate_threshold={THRESHOLD!r}",
                        "--set", f"material.strain_rate_break={BREAK!r}",
                        "--set", f"material.strain_rate_slopes=[{slopes[0]!r}, {slopes[1]!r}]",
                        "--set", f"material.strain_rate_filter={FILTER!r}"]
            done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if done.returncode != 0:
                sys.exit(f"{name}: demix failed:\n{done.stderr}")
        j = json.loads(summary.read_text())
        top = next(z for z in j["result"]["zones"] if z["name"] == "top")
        return top["peak_reaction"]

    static = {k: run(k, SLOW[k], None) for k in SLOW}
    rows = []
    for kind, rates in (("tension", TENSION_RATES), ("compression", COMPRESSION_RATES)):
        for rate in rates:
            rows.append({"kind": kind, "rate": rate, "slopes": "off",
                         "dif": run(kind, rate, None) / static[kind], "ceb": ceb(rate, kind)})
    best = None
    for s1 in LOW_SLOPES:
        for s2 in HIGH_SLOPES:
            err = []
            for kind, rates in (("tension", TENSION_RATES), ("compression", COMPRESSION_RATES)):
                for rate in rates:
                    dif = run(kind, rate, (s1, s2)) / static[kind]
                    rows.append({"kind": kind, "rate": rate, "slopes": f"{s1:g} {s2:g}", "dif": dif,
                                 "ceb": ceb(rate, kind)})
                    if kind == "tension":
                        err.append(math.log(dif / ceb(rate, kind)) ** 2)
            rms = math.sqrt(sum(err) / len(err))
            print(f"slopes {s1:g}, {s2:g}: RMS of log(DIF / DIF_CEB) in tension {rms:.3f}")
            if best is None or rms < best[0]:
                best = (rms, s1, s2)
    rms, s1, s2 = best
    with open(out / "dif.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["kind", "rate", "slopes", "dif", "ceb"])
        w.writeheader()
        w.writerows(rows)
    (out / "fit.toml").write_text(
        "# The strain-rate law fitted by scripts/fit_strain_rate.py on "
        f"{scenario.name}: RMS of log(DIF / DIF_CEB) in tension {rms:.3f}\n"
        f"strain_rate_threshold = {THRESHOLD!r}\nstrain_rate_break = {BREAK!r}\n"
        f"strain_rate_slopes = [{s1!r}, {s2!r}]\nstrain_rate_filter = {FILTER!r}\n")
    print(f"fitted: threshold {THRESHOLD:g} /s, break {BREAK:g} /s, slopes [{s1:g}, {s2:g}], filter {FILTER:g}; "
          f"RMS of log(DIF / DIF_CEB) in tension {rms:.3f}; static peaks: tension {static['tension'] / 1e3:.1f} kN, "
          f"compression {static['compression'] / 1e3:.1f} kN")
    for r in rows:
        if r["slopes"] in ("off", f"{s1:g} {s2:g}"):
            print(f"  {r['kind']:11s} {r['rate']:6g} /s  law {r['slopes']:10s} DIF {r['dif']:.2f}  CEB {r['ceb']:.2f}")

    fig, ax = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    grid = [10 ** (k / 20) for k in range(-60, 41)]
    for a, kind in zip(ax, ("tension", "compression")):
        a.plot(grid, [ceb(r, kind) for r in grid], "k-", label="CEB-FIP")
        a.plot(grid, [law_dif(r, s1, s2) for r in grid], "k:", label="local law (links)")
        for label, mark, key in (("DEM, law off (inertia)", "s", "off"), ("DEM, fitted law", "o", f"{s1:g} {s2:g}")):
            pts = [r for r in rows if r["kind"] == kind and r["slopes"] == key]
            a.plot([r["rate"] for r in pts], [r["dif"] for r in pts], mark, label=label)
        a.set_xscale("log")
        a.set_xlabel("strain rate [1/s]")
        a.set_title(kind)
        a.grid(alpha=0.3)
    ax[0].set_ylabel("dynamic increase factor")
    ax[0].legend(fontsize=8)
    fig.suptitle(f"Strain-rate law: slopes [{s1:g}, {s2:g}], threshold {THRESHOLD:g} /s, break {BREAK:g} /s")
    fig.tight_layout()
    fig.savefig(out / "dif.png", dpi=120)
    print(f"wrote {out / 'fit.toml'}, {out / 'dif.png'}")


if __name__ == "__main__":
    main()
