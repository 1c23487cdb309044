#!/usr/bin/env python3
"""Fit the strain-rate law (docs/fracture.md) so that a DE sample's
macroscopic dynamic increase factor (DIF) follows a tension curve with T's
law and CEB-FIP's compression curve with C0's own law (REFERENCE.md sec. 8),
as the seed does after Hentz (2003).

    fit_strain_rate.py [SCENARIO] [-o DIR] [--demix build/demix] [--tension malvar-ross|ceb]

SCENARIO (default examples/13-beam-impact/strain-rate.toml) is a prism whose
end zones `bottom` and `top` move apart at +-0.01 m/s. For each macroscopic
rate the script writes a copy with the zones' velocities set to give that
rate (2 v / L), in tension and in compression, and runs it with demix:
first with the law off (the DIF that inertia alone gives), then for each
candidate. The static strengths are those of the slowest runs with the law
off. The threshold, 1e-5 /s, is shared by both laws.

- **T** follows the tension curve: by default Malvar & Ross (1998), CEB's
  form refitted to tension tests (it turns to the 1/3 power at 1 /s, where
  CEB-FIP MC90 waits until 30 /s and falls well below the spall data);
  `--tension ceb` takes MC90's. The break and the 1/3 power above it are
  the curve's; the slope below is chosen on a grid for the least RMS of
  log(DIF / DIF_curve) over the tension runs.
- **C0** follows CEB-FIP MC90 in compression, with its own law
  (material.cohesion_strain_rate_*): break at 30 /s, 1/3 above, the slope
  below chosen on a grid over the compression runs with T's law fitted.
  From 10 /s on the prism's inertia alone gives more than CEB's increase
  (the lateral confinement of a fast-loaded sample, which Hentz et al.
  (2004) also found), so C0's slope is small.

Above the rates used, a 0.2 m prism is no longer loaded evenly, so the high
slopes are the curves' own 1/3, not fitted. Writes DIR/dif.csv (every run),
DIR/fit.toml (the six material.*strain_rate_* keys) and DIR/dif.png (the
fit, the figure of docs/notes/strain-rate-law.md). Runs without a shell; its 50 runs take
about a minute on 2 cores. A run already in DIR/runs is reused only if its
stamp (DIR/runs/NAME.key) says that this same demix binary, by SHA-256,
made it from the same scenario and command; any other is run again."""
import argparse
import csv
import hashlib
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
THRESHOLD, FILTER = 1e-5, 0.01
COMPRESSION_BREAK = 30.0  # CEB's, for C0
# Rates at which the prism is still loaded about evenly: the end slabs' wave
# stress rho c v stays under half the strength, and the peak comes after a
# few P-wave transits. Faster, the peak is the wave's, not the concrete's.
TENSION_RATES = [0.1, 1.0, 3.0]
COMPRESSION_RATES = [1.0, 10.0, 30.0]
SLOW = {"tension": 0.01, "compression": 0.1}  # the static reference runs
LOW_SLOPES = [0.02, 0.025, 0.03, 0.035, 0.04, 0.045]  # T's, below its break
COHESION_SLOPES = [0.0, 0.005, 0.01, 0.015, 0.02, 0.025, 0.03]  # C0's, below 30 /s
HIGH = 1 / 3  # above the breaks: the curves' own power


def ceb(rate, kind, fcm=33e6):
    """CEB-FIP MC90 DIF of the tensile or compressive strength."""
    if kind == "tension":
        d = 1 / (10 + 6 * fcm / 10e6)
        r0, beta = 3e-6, 10 ** (7.112 * d - 2.33)
        return (rate / r0) ** (1.016 * d) if rate <= 30 else beta * (rate / r0) ** (1 / 3)
    a = 1 / (5 + 9 * fcm / 10e6)
    r0, gamma = 30e-6, 10 ** (6.156 * a - 2)
    return (rate / r0) ** (1.026 * a) if rate <= 30 else gamma * (rate / r0) ** (1 / 3)


def malvar_ross(rate, fcm=33e6):
    """Malvar & Ross (1998) DIF of the tensile strength."""
    d = 1 / (1 + 8 * fcm / 10e6)
    r0, beta = 1e-6, 10 ** (6 * d - 2)
    return (rate / r0) ** d if rate <= 1 else beta * (rate / r0) ** (1 / 3)


TENSION_CURVES = {"malvar-ross": ("Malvar & Ross", malvar_ross, 1.0),
                  "ceb": ("CEB-FIP MC90", lambda r: ceb(r, "tension"), 30.0)}


def law_dif(rate, s1, s2, brk):
    if rate <= THRESHOLD:
        return 1.0
    return math.exp(s1 * math.log(min(rate, brk) / THRESHOLD) + s2 * math.log(max(rate, brk) / brk))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scenario", nargs="?", default=str(ROOT / "examples/13-beam-impact/strain-rate.toml"))
    p.add_argument("-o", "--out", default=str(ROOT / "results/13-beam-impact/strain-rate"))
    p.add_argument("--demix", default=str(ROOT / "build/demix"))
    p.add_argument("--tension", choices=sorted(TENSION_CURVES), default="malvar-ross",
                   help="the tension curve T's law follows (default: Malvar & Ross 1998)")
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

    demix_binary = pathlib.Path(args.demix)
    if not demix_binary.is_file():
        sys.exit(f"{demix_binary}: no demix binary there (build it with scripts/build.sh, or pass --demix)")
    demix_hash = hashlib.sha256(demix_binary.read_bytes()).hexdigest()
    made, used = [], set()  # the runs made now; every run the fit reads
    curve_name, curve, brk = TENSION_CURVES[args.tension]
    target = {"tension": curve, "compression": lambda r: ceb(r, "compression")}

    def run(kind, rate, law):
        """Peak force of one run; law None (off) or (T's low slope, C0's low slope or None: T's law)."""
        name = f"{kind}-{rate:g}" + (f"-{args.tension}-s{law[0]:g}" + (f"-c{law[1]:g}" if law[1] is not None else "")
                                     if law else "-off")
        folder = out / "runs" / name
        summary = folder / "summary.json"
        used.add(name)
        v = 0.5 * rate * length * (1 if kind == "tension" else -1)
        copy = out / "runs" / f"{name}.toml"
        peak_strain = 3e-4 if kind == "tension" else 5e-3
        ramp = 0.1 * peak_strain / rate  # a gentle start: no wave front of the full rho c v
        scenario_copy = (text.replace("velocity = [0, 0, -0.01]", f"velocity = [0, 0, {-v!r}]")
                         .replace("velocity = [0, 0, 0.01]", f"velocity = [0, 0, {v!r}]")
                         .replace("ramp = 1e-5", f"ramp = {ramp!r}"))
        cmd = [args.demix, "run", str(copy), "-o", str(folder), "--set",
               f"loading.duration={3 * peak_strain / rate + 2e-4!r}"] + overrides
        if law:
            cmd += ["--set", f"material.strain_rate_threshold={THRESHOLD!r}",
                    "--set", f"material.strain_rate_break={brk!r}",
                    "--set", f"material.strain_rate_slopes=[{law[0]!r}, {HIGH!r}]",
                    "--set", f"material.strain_rate_filter={FILTER!r}"]
            if law[1] is not None:
                cmd += ["--set", f"material.cohesion_strain_rate_break={COMPRESSION_BREAK!r}",
                        "--set", f"material.cohesion_strain_rate_slopes=[{law[1]!r}, {HIGH!r}]"]
        # A run is reused only if this very binary made it from this very
        # scenario and command: one left by an older demix is run again.
        key = json.dumps({"demix_sha256": demix_hash, "scenario": scenario_copy, "command": cmd[1:]}, indent=1)
        stamp = out / "runs" / f"{name}.key"
        if not (summary.exists() and stamp.exists() and stamp.read_text() == key):
            copy.parent.mkdir(parents=True, exist_ok=True)
            stamp.unlink(missing_ok=True)  # ours: no stale stamp may vouch for a run cut short
            copy.write_text(scenario_copy)
            done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if done.returncode != 0:
                sys.exit(f"{name}: demix failed:\n{done.stderr}")
            stamp.write_text(key)
            made.append(name)
        j = json.loads(summary.read_text())
        top = next(z for z in j["result"]["zones"] if z["name"] == "top")
        return top["peak_reaction"]

    static = {k: run(k, SLOW[k], None) for k in SLOW}
    rates = {"tension": TENSION_RATES, "compression": COMPRESSION_RATES}
    rows = []

    def measure(kind, law, label):
        err = []
        for rate in rates[kind]:
            dif = run(kind, rate, law) / static[kind]
            rows.append({"kind": kind, "rate": rate, "law": label, "dif": dif, "target": target[kind](rate)})
            err.append(math.log(dif / target[kind](rate)) ** 2)
        return math.sqrt(sum(err) / len(err))

    for kind in rates:
        measure(kind, None, "off")
    def best(kind, grid, law, label, curve):
        """The grid's slope of least RMS of log(DIF / target) over the runs of `kind`."""
        fits = []
        for x in grid:
            rms = measure(kind, law(x), label(x))
            print(f"{label(x)}: RMS of log(DIF / DIF_{curve}) in {kind} {rms:.3f}")
            fits.append((rms, x))
        return min(fits)

    # T first, on the tension runs (C0 barely matters there), then C0 on the
    # compression runs with that T.
    rms_t, s1 = best("tension", LOW_SLOPES, lambda x: (x, None), lambda x: f"T {x:g}", args.tension)
    rms_c, c1 = best("compression", COHESION_SLOPES, lambda x: (s1, x), lambda x: f"T {s1:g}, C0 {x:g}", "CEB")
    final = f"T {s1:g}, C0 {c1:g}"
    rms_t = measure("tension", (s1, c1), final)  # the tension runs with both laws as fitted
    with open(out / "dif.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["kind", "rate", "law", "dif", "target"])
        w.writeheader()
        w.writerows(rows)
    (out / "fit.toml").write_text(
        "# The strain-rate laws fitted by scripts/fit_strain_rate.py on "
        f"{scenario.name}: T to {curve_name} in tension (RMS of log(DIF / target) {rms_t:.3f}), "
        f"C0 to CEB-FIP MC90 in compression ({rms_c:.3f})\n"
        f"strain_rate_threshold = {THRESHOLD!r}\nstrain_rate_break = {brk!r}\n"
        f"strain_rate_slopes = [{s1!r}, {HIGH!r}]\nstrain_rate_filter = {FILTER!r}\n"
        f"cohesion_strain_rate_break = {COMPRESSION_BREAK!r}\ncohesion_strain_rate_slopes = [{c1!r}, {HIGH!r}]\n")
    print(f"fitted: T slopes [{s1:g}, 1/3] with the break at {brk:g} /s ({curve_name}; RMS {rms_t:.3f}), "
          f"C0 slopes [{c1:g}, 1/3] with the break at {COMPRESSION_BREAK:g} /s (CEB compression; RMS {rms_c:.3f}); "
          f"static peaks: tension {static['tension'] / 1e3:.1f} kN, compression {static['compression'] / 1e3:.1f} kN")
    for r in rows:
        if r["law"] in ("off", final):
            print(f"  {r['kind']:11s} {r['rate']:6g} /s  law {r['law']:16s} DIF {r['dif']:.2f}  target {r['target']:.2f}")

    fig, ax = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    grid = [10 ** (k / 20) for k in range(-60, 41)]
    for a, kind in zip(ax, ("tension", "compression")):
        a.plot(grid, [target[kind](r) for r in grid], "k-", label=curve_name if kind == "tension" else "CEB-FIP MC90")
        if kind == "tension" and args.tension != "ceb":
            a.plot(grid, [ceb(r, kind) for r in grid], "k--", lw=0.8, label="CEB-FIP MC90")
        local = [law_dif(r, s1, HIGH, brk) if kind == "tension" else law_dif(r, c1, HIGH, COMPRESSION_BREAK) for r in grid]
        a.plot(grid, local, "k:", label="local law (links): " + ("T" if kind == "tension" else "C0"))
        for label, mark, key in (("DEM, laws off (inertia)", "s", "off"), ("DEM, fitted laws", "o", final)):
            pts = [r for r in rows if r["kind"] == kind and r["law"] == key]
            a.plot([r["rate"] for r in pts], [r["dif"] for r in pts], mark, label=label)
        a.set_xscale("log")
        a.set_xlabel("strain rate [1/s]")
        a.set_title(kind)
        a.grid(alpha=0.3)
    ax[0].set_ylabel("dynamic increase factor")
    ax[0].legend(fontsize=8)
    ax[1].legend(fontsize=8)
    fig.suptitle(f"Strain-rate laws: T [{s1:g}, 1/3] from {brk:g} /s, C0 [{c1:g}, 1/3] from {COMPRESSION_BREAK:g} /s, "
                 f"threshold {THRESHOLD:g} /s")
    fig.tight_layout()
    fig.savefig(out / "dif.png", dpi=120)
    print(f"{len(made)} of the {len(used)} runs made now, the others reused from {out / 'runs'} "
          f"(made by this same demix binary from the same scenario and command)")
    print(f"wrote {out / 'fit.toml'}, {out / 'dif.png'}")


if __name__ == "__main__":
    main()
