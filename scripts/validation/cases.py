"""The validation cases: for each, the example whose run.sh reruns it, whether
the quick subset runs it, and what its results are held against.

A case's `measure(out, quick)` reads what `examples/<example>/run.sh` wrote
under `out` (the DEMIX_RESULTS of that run) and returns its figures and the
PNGs its page shows. Each figure names its reference and where its
tolerance comes from: the seed's figure, the experiment's scatter, or the
code's own (its run-to-run or packing-to-packing spread)."""
import csv
import json
import math
import pathlib
import re
import sys
import tomllib
from dataclasses import dataclass
from typing import Callable

from figures import at_least, at_most, between, failed, holds, shown, within

SCRIPTS = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(SCRIPTS))
import perforation_formulas as pf  # noqa: E402


@dataclass
class Case:
    slug: str                       # the page's name: docs/validation/<slug>.md
    title: str
    example: str                    # examples/<example>/run.sh reruns it
    quick: bool                     # in the --quick subset
    measure: Callable               # (out, quick) -> (figures, plots)


def summary(path: pathlib.Path):
    return json.loads((path / "summary.json").read_text())


def rows(path: pathlib.Path):
    with open(path / "series.csv") as f:
        return list(csv.DictReader(f))


def existing(*paths):
    return [p for p in paths if p.is_file()]


# --- the packing series (seed Figs. 2-4) ----------------------------------

def packing(out, quick):
    d = out / "02-packing-series"
    samples = {int(p.name.split("-")[1]): summary(p)["metrics"]
               for p in sorted(d.glob("sample-*")) if (p / "summary.json").is_file()}
    finest = max(samples)
    aniso = max(r["anisotropy"] for n, m in samples.items() if n >= 4 for r in m["rosettes"])
    figs = [
        at_most(f"fabric anisotropy, samples 4 to {finest} (largest of the 3 planes)", aniso, 0.02,
                "isotropic from sample 4 (seed, Fig. 4)",
                "seed Fig. 4; the limit is ours: sample 1, visibly anisotropic, has 0.025", digits=3),
        between(f"solid fraction, sample {finest}", samples[finest]["solid_fraction"], 0.60, 0.70,
                "0.6-0.63 for geometric padding alone (recalled)",
                "the literature, recalled; the upper bound is padding with densification (about 0.7)", digits=3),
        at_most("largest overlap, all samples", max(m["max_overlap"] for m in samples.values()), 1e-4,
                "max_overlap_rate 1e-4 (SpherePadder++'s default)", "the padding's own tolerance", digits=None),
        shown(f"DEs of sample {finest}", f"{samples[finest]['count']:,}", "a series refined 1 to 9 tets per edge",
              "seed Fig. 2"),
    ]
    return figs, existing(d / "series.png")


# --- the elastic consistency study (seed Tables 1-2) ----------------------

def elastic_consistency(out, quick):
    d = out / "07-elastic-consistency"
    cal = summary(d / "calibration")
    e_t, nu_t = cal["young_modulus_target"], cal["poisson_ratio_target"]
    g_t = e_t / (2 * (1 + nu_t))
    err = lambda v, t: 100 * abs(v / t - 1)
    comp = {n: summary(d / f"compression-{n}")["result"] for n in range(2, 10) if (d / f"compression-{n}").is_dir()}
    shear = {n: summary(d / f"shear-{n}")["result"] for n in range(2, 10) if (d / f"shear-{n}").is_dir()}
    e4 = max(err(r["young_modulus"], e_t) for n, r in comp.items() if n >= 4)
    nu3 = max(err(r["poisson_ratio"], nu_t) for n, r in comp.items() if n >= 3)
    g3 = max(err(r["shear_modulus"], g_t) for n, r in shear.items() if n >= 3)
    last = max(comp)
    figs = [
        at_most(f"E error, samples 4-{last} (alpha, beta, gamma of sample 4)", e4, 8.0,
                "at most 8 % on samples 3-9 (seed, Table 1)", "seed Table 1", unit="%", digits=1),
        at_most(f"nu error, samples 3-{last}", nu3, 8.0, "at most 8 % on samples 3-9 (seed, Table 1)",
                "seed Table 1", unit="%", digits=1),
        at_most(f"G error in pure shear, cubes 3-{max(shear)}", g3, 7.8, "at most 7.8 % (seed, Table 2)",
                "seed Table 2", unit="%", digits=1),
    ]
    if 3 in comp:
        figs.append(shown("E error, sample 3", err(comp[3]["young_modulus"], e_t), "1.8 % (seed, Table 1)",
                          "known not to match: the free sides' layer of large DEs", unit="%", digits=1))
    return figs, existing(d / "consistency.png")


# --- compression to failure -------------------------------------------------

SIGMA_C = 33e6  # [Pa] the seed's concrete

def compression(out, quick):
    d = out / "09-compression-failure"
    figs, plots = [], []
    for s in ["sample-3"] + ([] if quick else ["sample-4"]):
        r = summary(d / s)["result"]
        peak = abs(r["peak_stress"])
        figs.append(within(f"sigma_c, {s.replace('-', ' ')} ({r['particles']:,} DEs)", peak / 1e6, SIGMA_C / 1e6,
                           0.05, "seed: f_c = 33 MPa (Gabet 2006); +-5 %: ours, the tolerance C0 is identified to", unit="MPa", digits=1,
                           what="the seed's f_c"))
        last = abs(float(rows(d / s)[-1]["stress"]))
        figs.append(at_most(f"stress at the end over the peak, {s.replace('-', ' ')}", last / peak, 0.8,
                            "past the peak: the sample softens (seed, Fig. 8)", "ours: the run goes on past the peak",
                            digits=2))
        plots += existing(d / s / "curves.png")
    return figs, plots


# --- the Brazilian test with FE bearing strips -----------------------------

SIGMA_T = 3.3e6  # [Pa] the seed's

def brazilian(out, quick):
    d = out / "08-brazilian-test" / "fe-strips"
    b = json.loads((d / "brazilian.json").read_text())
    n = summary(d)["result"]["particles"]
    cores = sorted(b.get("core_fragments", []), reverse=True) + [0, 0]
    opening = b.get("crack_opening_along_length") or [0.0]
    figs = [
        within("sigma_t = 2 P / (pi d L)", b["tensile_strength"] / 1e6, SIGMA_T / 1e6, 0.10,
               "seed: 3.3 MPa; +-10 %: ours, the tolerance T is identified to", unit="MPa", digits=2,
               what="the seed's sigma_t"),
        at_most("kinetic / elastic energy at the peak", b["kinetic_to_elastic_at_peak"], 0.05,
                "quasi-static", "ours: below 5 % the loading rate does not set the strength", digits=3),
        holds("split into two halves", f"core fragments of {cores[0]:,} and {cores[1]:,} of {n:,} DEs",
              min(cores[:2]) >= 0.4 * n, "one vertical crack along the whole length (seed, Fig. 11)",
              "seed Fig. 11; ours: a half is whole when it keeps 40 % of the DEs"),
        at_least("crack opening, smallest along the length", 1e3 * min(opening), 1.0,
                 "the halves apart along the whole length", "ours: 1 mm, a fifth of a DE", unit="mm", digits=1),
    ]
    return figs, existing(d / "split.png", d / "curves.png", d / "reactions.png")


# --- the Nooru-Mohamed plate -------------------------------------------------

PS_TEST = 27.5e3  # [N] the largest shear force of load path 4c

def nooru_mohamed(out, quick):
    d = out / "10-nooru-mohamed"
    log = (d.parent / "log.txt").read_text() if (d.parent / "log.txt").is_file() else ""
    m = re.search(r"largest Ps held: (\d+) N", log)
    tilt = {}
    for p in ("4a", "4b", "4c"):
        c = json.loads((d / p / "cracks.json").read_text())
        angles = [abs(c[k]) for k in ("left_inclination_deg", "right_inclination_deg") if c[k] is not None]
        tilt[p] = sum(angles) / len(angles) if angles else None
    figs = [
        at_most("4a (Ps = 5 kN): the cracks' slope at the notch tips", tilt["4a"], 15,
                "nearly horizontal cracks (seed Figs. 14, 16; Nooru-Mohamed 1992)",
                "seed Figs. 14, 16; 15 deg: about a DE's rise over the 60 mm fitted", unit="deg", digits=0),
        at_least("4c (Ps = 27.5 kN): the cracks' slope at the notch tips", tilt["4c"], 20,
                 "strongly curved cracks (seed Figs. 14, 16)", "seed Figs. 14, 16", unit="deg", digits=0),
        holds("the cracks bend more as Ps grows", " < ".join(f"{tilt[p]:.0f}" for p in tilt) + " deg",
              None not in tilt.values() and tilt["4a"] < tilt["4b"] < tilt["4c"],
              "4a < 4b < 4c (seed, Fig. 16)", "seed Fig. 16"),
        shown("largest Ps held (top free)", float(m.group(1)) / 1e3 if m else None,
              "27.5 kN (Nooru-Mohamed 1992, path 4c)", "known not to match: the plate holds more", unit="kN",
              digits=2),
    ]
    return figs, existing(*(d / p / "damage.png" for p in ("4a", "4b", "4c")))


# --- the pull-outs -----------------------------------------------------------

import plot_pullout  # noqa: E402

BARS = {"ha12": (0.012, 0.06, 0.007), "ha8": (0.008, 0.04, 0.005)}  # diameter, bonded length, s3 [m]

def pull_out(out, quick):
    d = out / "11-pull-out"
    figs, plots = [], []
    for bar in ["ha12"] + ([] if quick else ["ha8"]):
        phi, lb, s3 = BARS[bar]
        c = plot_pullout.bond_curve(d / bar, phi, lb, 25e6, s3)
        name = bar.upper()
        if not quick:
            with open(d / f"{bar}-calibration" / "calibration.toml", "rb") as f:
                bond = tomllib.load(f)["bond"]
            figs.append(shown(f"{name}: lambda_a identified", bond["interaction_factor"],
                              "2 (HA12) and 4 (HA8) bundled", "the candidate of least curve error", digits=1))
        figs.append(within(f"{name}: tau_max", c["tau_max"] / 1e6, c["tau_max_mc2010"] / 1e6, 0.10,
                           "fib MC2010; +-10 %: ours, the spread of tau_max over the candidates near the best",
                           unit="MPa", digits=2, what="fib MC2010, f_ck = 25 MPa, confined, good bond"))
        err = None if c["curve_error"] is None else 100 * c["curve_error"]
        figs.append(at_most(f"{name}: curve error over 0 to s3", err, 3.0, "the MC2010 curve (RMS over tau_max)",
                            "ours: the next candidates of lambda_a err by 1.4 to 6.5 %", unit="%", digits=2))
        plots += existing(d / f"{bar}-bond-slip.png")
    return figs, plots


# --- the tie in tension --------------------------------------------------------

import plot_tie  # noqa: E402


def tie(out, quick):
    d = out / "12-tie"
    width, f_ct, e_s, e_c = 0.1, SIGMA_T, 210e9, 30e9
    sec = plot_tie.section(width, 0.012)
    lt, srmax = sec["lt"], sec["mc2010"]
    first_crack = (width ** 2 - sec["area"]) * (1 + e_s / e_c * sec["rho"]) * f_ct
    bar = summary(d)["result"]["bars"][0]
    cracked = next((r for r in rows(d) if int(r["rebar_cracks"]) > 0), None)
    force = None if cracked is None else plot_tie.tie_force(cracked)
    sp = bar["crack_spacing"]
    figs = [
        within("first crack: the tie's force", None if force is None else force / 1e3, first_crack / 1e3, 0.20,
               "tie theory; +-20 %: ours, f_ct is identified within +-10 % (the Brazilian tolerance) and the "
               "packing's local strength scatters about it", unit="kN",
               digits=1, what="A_c (1 + n rho) f_ct, f_ct = 3.3 MPa (the seed's)"),
        at_least("cracks at the end", bar["crack_count"], 3, "stabilised cracking (seed, Fig. 22a)",
                 "tie theory: 1.15 m over at most 2 l_t", digits=0),
        between("mean crack spacing", 1e3 * sp["mean"], 1e3 * lt, 2e3 * lt, "l_t to 2 l_t, l_t = phi / (7.2 rho)",
                "tie theory (tau_bm = 1.8 f_ctm, fib MC2010)", unit="mm", digits=0),
        at_most("largest crack spacing", 1e3 * sp["max"], 1e3 * srmax, "s_r,max = 2 (c + l_t), fib MC2010 (7.6.4)",
                "MC2010's maximum", unit="mm", digits=0),
    ]
    return figs, existing(out / "12-tie-tie.png")


# --- the RC beam under impact -----------------------------------------------------

import plot_impact  # noqa: E402
import plug_angle  # noqa: E402

RESIDUAL = 24e-3  # [m] the test's residual deflection (Chambart 2009)

def beam_impact(out, quick):
    d = out / "13-beam-impact" / "case"
    figs, plots = [], []
    for mesh in ["mesh1"] + ([] if quick else ["mesh2"]):
        label = "mesh 1" if mesh == "mesh1" else "mesh 2"
        r = rows(d / mesh)
        end = plot_impact.end_state(r, 0.005)
        figs.append(holds(f"{label}: the beam settles", f"at {1e3 * end['time']:.1f} ms" if end["settled"] else
                          f"not by {1e3 * end['time']:.0f} ms", end["settled"], "at rest after the impact",
                          "ours: the bars move less than 1 mm over 5 ms"))
        figs.append(within(f"{label}: residual deflection", 1e3 * end["residual"], 1e3 * RESIDUAL, 0.30,
                           "the test; +-30 %: ours, one run is one draw of the packings' spread (mesh 1: "
                           "26.7 mm on average over eight runs, sd 1.7 mm; 2.5 sd above the mean is +29 %)",
                           unit="mm", digits=1, what="Chambart 2009, in the seed"))
        if mesh == "mesh1":
            angles = plug_angle.crack_angles(d / mesh, 0.65)
            for side, a in zip(("west", "east"), angles):
                figs.append(between(f"{label}: the plug's crack, {side}", None if math.isnan(a) else a, 30, 80,
                                    "oblique cracks bound a plug (seed, Figs. 25, 27)",
                                    "seed Figs. 25, 27: neither vertical (90) nor flat", unit="deg", digits=0))
            share = plot_impact.energy_balance(r)["unaccounted_share"]
            figs.append(at_most(f"{label}: energy not accounted for, largest over the run",
                                100 * max(abs(s) for s in share), 1.0, "the balance closes",
                                "ours: the explicit integration's error", unit="%", digits=2))
        else:
            figs.append(shown(f"{label}: the impactor's travel", 1e3 * end["head_travel"],
                              "the residual deflection, about", "known not to match: it sinks through the rubble",
                              unit="mm", digits=0))
        if mesh == "mesh1" and not quick:
            seeds = [d / "mesh1"] + [d / f"mesh1-seed-{k}" for k in (2, 3)]
            mean = sum(plot_impact.end_state(rows(s), 0.005)["residual"] for s in seeds) / len(seeds)
            figs.append(within("mesh 1: residual deflection, mean of packing seeds 1-3", 1e3 * mean, 1e3 * RESIDUAL,
                               0.20, "the test; +-20 %: ours, the model's own mean is +11 % on the test, and a mean of "
                               "three packings scatters about it by 1 mm (sd)", unit="mm", digits=1,
                               what="Chambart 2009, in the seed"))
        bars = [p for p in summary(d / mesh)["result"]["fe_parts"] if "broken_elements" in p]
        broken = sum(p["broken_elements"] for p in bars)
        figs.append(holds(f"{label}: bars whole", "all whole" if not broken else f"{broken} elements broken",
                          not broken, "the bars did not break (the test)", "the test"))
        plots += existing(d / f"{mesh}-impact.png", d / f"{mesh}-plug.png", d / f"{mesh}-bars.png")
    return figs, plots


# --- the RC slab perforated by a hard missile (IRIS_2010) ---------------------------

def slab_perforation(out, quick):
    d = out / "15-slab-perforation" / "case"
    run = "reduced" if quick else "slab"
    f = json.loads((d / f"{run}.json").read_text())
    label = "0.4-scale slab" if quick else "mesh 1"
    # Recht-Ipson's residual speed on the formulas' ballistic limits at the model's f_c, for slab.toml's
    # slab, bars (0.35 %) and missile: from the missile carrying the model's whole cone along (the lower
    # bound) to the missile alone (the higher).
    mass, speed, fc, diameter, thickness = f["missile_mass"], f["impact_speed"], 33e6, 0.168, 0.25
    degen = pf.degen_limit(mass, diameter, thickness, fc, pf.NOSE["flat"])
    cea = pf.cea_edf_limit(mass, diameter, thickness, fc, 2400.0, 0.35)
    cone = f.get("cone_mass") or 0.0
    low, high = pf.recht_ipson(speed, max(degen, cea), mass, cone), pf.recht_ipson(speed, min(degen, cea), mass)
    residual = (shown(f"{label}: the missile's residual speed", f["residual_speed"], "not public",
                      "the 0.4-scale slab has no reference of its own", unit="m/s", digits=1) if quick else
                between(f"{label}: the missile's residual speed", f["residual_speed"], low, high,
                        f"the tests' not public; Recht-Ipson on Degen's and CEA-EDF's limits at f_c 33 MPa "
                        f"({degen:.0f} and {cea:.0f} m/s), from the missile carrying the model's {cone:.0f} kg "
                        f"cone along to the missile alone",
                        "scripts/perforation_formulas.py (sources in its header)", unit="m/s", digits=1))
    figs = [
        holds(f"{label}: perforated at 135 m/s", "perforated" if f["perforated"] else "not perforated",
              f["perforated"], "perforated, three tests of three", "the IRIS_2010 punching tests (CNSC abstract)"),
        residual,
        between(f"{label}: the punching cone's angle from the slab's plane", f["cone_angle"], 20, 60,
                "30-45 deg, what punching-shear codes assume", "those codes; the 20-60 bounds are ours",
                unit="deg", digits=0),
        at_most(f"{label}: energy not accounted for at the end", 100 * abs(f["energy"]["balance_error"]), 1.0,
                "the balance closes", "ours: the explicit integration's error", unit="%", digits=2),
        shown(f"{label}: rear scabbing, equivalent diameter", 1e3 * f["scabbing"]["diameter"],
              "not public", "the tests' crater and scabbing sizes were not found", unit="mm", digits=0),
    ]
    return figs, existing(d / f"{run}-missile.png", d / f"{run}-damage.png")


# --- the resolution study ----------------------------------------------------------

def resolution(out, quick):
    d = out / "14-resolution"
    text = (d / "table.md").read_text()
    m = re.search(r"Converged within 5 % from ([\d.]+) Rmax", text)
    figs = [at_most("converged E from (section over Rmax)", float(m.group(1)) if m else None, 19,
                    "the threshold pack, run and calibrate warn below", "the code's own guard", digits=1)]
    return figs, existing(d / "resolution.png")


CASES = [
    Case("packing", "Packing series and isotropy (seed Figs. 2-4)", "02-packing-series", True, packing),
    Case("elastic-consistency", "Elastic consistency (seed Tables 1-2)", "07-elastic-consistency", True,
         elastic_consistency),
    Case("compression", "Compression to failure", "09-compression-failure", True, compression),
    Case("brazilian", "Brazilian test with FE strips", "08-brazilian-test", True, brazilian),
    Case("nooru-mohamed", "Nooru-Mohamed plate", "10-nooru-mohamed", False, nooru_mohamed),
    Case("pull-out", "Pull-outs against fib MC2010", "11-pull-out", True, pull_out),
    Case("tie", "Tie in tension (seed Figs. 21-24)", "12-tie", True, tie),
    Case("beam-impact", "RC beam under hard impact (seed Figs. 25-29)", "13-beam-impact", True, beam_impact),
    Case("resolution", "Resolution of a member", "14-resolution", False, resolution),
    Case("slab-perforation", "RC slab perforated by a hard missile (IRIS_2010)", "15-slab-perforation", False,
         slab_perforation),
]


def measure(case, out, quick):
    """A case's figures and plots; a figure that says why when its results
    cannot be read."""
    try:
        return case.measure(out, quick)
    except (OSError, KeyError, ValueError, IndexError, TypeError, StopIteration, SystemExit) as e:
        return [failed("its results", f"could not be read: {type(e).__name__}: {e}")], []
