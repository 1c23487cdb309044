#!/usr/bin/env python3
"""The histories of the RC beam under hard impact (seed Fig. 29) from a demix
run of examples/13-beam-impact, against the test's residual deflection.

    plot_impact.py RESULT_DIR [--residual 0.024] [--settle 0.005] [--height 0.2]

Reads series.csv (the impactor probe's impactor_fz and impactor_uz, the
midspan probes south_mid_uz and north_mid_uz on the bottom bars, the
energies) and writes RESULT_DIR-impact.png beside the folder: the impact
force, the midspan deflection with the measured 24 mm +-15 %, and the
energies (what the impactor brought, kinetic, elastic, and the rest:
dissipated, and of it the links' fracture and the DE-DE friction when the
run has them). Prints the figures docs/validation/beam-impact.md quotes. The residual
deflection is the mean over the last `--settle` seconds; the spread over
that window says whether the beam has settled. An impactor that travels
more than the beam's height went through the beam; bars that still move by more
than 1 mm over that window, or an impactor that keeps more than 1 % of
the energy it brought, have not settled. The script says so, and the
bars' deflection is then not a residual deflection to set against the
test. A settled beam whose impactor still sinks into its crushed top is
said too, and so are bars that broke (summary.json's fe_parts; the test's
did not). scripts/bar_profile.py splits the bars' deflection into the
beam's halves turning and the bars' own bending under the plug."""
import argparse
import csv
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


IMPACT_SPEED = 8.3  # [m/s], the test's


def end_state(rows, window):
    """The beam at the end of a run, from series.csv's rows: the bars' mean
    midspan deflection over the last `window` seconds and its spread there,
    the impactor's downward speed over that window and its largest travel
    [m, m/s], whether the run has settled, and the deflection's history.
    Settled: the bars move by less than 1 mm over the window, and the
    impactor keeps less than 1 % of the energy it brought."""
    t = [float(r["time"]) for r in rows]
    deflection = [-0.5 * (float(r["south_mid_uz"]) + float(r["north_mid_uz"])) for r in rows]
    head = [-float(r["impactor_uz"]) for r in rows]
    late = [k for k in range(len(t)) if t[k] >= t[-1] - window]
    spread = max(deflection[k] for k in late) - min(deflection[k] for k in late)
    head_speed = (head[late[-1]] - head[late[0]]) / max(t[late[-1]] - t[late[0]], 1e-12)
    return {
        "time": t[-1],
        "residual": sum(deflection[k] for k in late) / len(late),
        "spread": spread,
        "head_speed": head_speed,
        "head_travel": max(head),
        "settled": spread < 1e-3 and (head_speed / IMPACT_SPEED) ** 2 < 0.01,
        "history": (t, deflection),
    }


def energy_balance(rows):
    """The energies of series.csv's rows: kinetic, elastic, work, each
    mechanism's dissipation (None for fracture and friction without the
    concrete law), the energy at t = 0 (e0), all that is neither kinetic nor
    elastic (dissipated), and, per row, the share of what was brought that
    no mechanism accounts for: the integration's error."""
    col = lambda k: [float(r[k]) for r in rows]
    has = lambda k: k in rows[0]
    zero = [0.0] * len(rows)
    b = {"kinetic": col("kinetic_energy"), "elastic": col("elastic_energy"), "work": col("work"),
         "fracture": col("fracture_energy") if has("fracture_energy") else None,
         "friction": col("friction_energy") if has("friction_energy") else None,
         "fe_friction": col("fe_friction_energy") if has("fe_friction_energy") else zero,
         "plastic": col("fe_plastic_energy") if has("fe_plastic_energy") else zero,
         "bond": col("bond_energy") if has("bond_energy") else zero}
    mechanisms = [b["fracture"] or zero, b["friction"] or zero, b["fe_friction"], b["plastic"], b["bond"]]
    # The energy at t = 0, the impactor's: the first sample comes one sample
    # interval into the impact, and what had been dissipated and worked by
    # then is counted from t = 0 (the balance is assumed to close over it).
    b["e0"] = b["kinetic"][0] + b["elastic"][0] + sum(m[0] for m in mechanisms) - b["work"][0]
    b["dissipated"] = [b["e0"] + w - k - e for k, e, w in zip(b["kinetic"], b["elastic"], b["work"])]
    b["unaccounted_share"] = [(b["dissipated"][k] - sum(m[k] for m in mechanisms)) / (b["e0"] + b["work"][k])
                              for k in range(len(rows))]
    return b


def main():
    a = argparse.ArgumentParser()
    a.add_argument("dir")
    a.add_argument("--residual", type=float, default=0.024, help="measured residual deflection [m]")
    a.add_argument("--settle", type=float, default=0.005, help="window at the end for the residual [s]")
    a.add_argument("--height", type=float, default=0.2, help="the beam's height [m]")
    args = a.parse_args()
    d = pathlib.Path(args.dir)
    with open(d / "series.csv") as f:
        rows = list(csv.DictReader(f))
    col = lambda k: [float(r[k]) for r in rows]
    t = col("time")
    force = col("impactor_fz")
    head = [-u for u in col("impactor_uz")]
    b = energy_balance(rows)
    kinetic, elastic, work, e0, dissipated = b["kinetic"], b["elastic"], b["work"], b["e0"], b["dissipated"]
    fracture, friction, fe_friction, plastic, bond = (b[k] for k in ("fracture", "friction", "fe_friction", "plastic", "bond"))

    peak = max(range(len(t)), key=lambda k: force[k])
    end = end_state(rows, args.settle)
    residual, spread, head_speed = end["residual"], end["spread"], end["head_speed"]  # head_speed: down > 0
    deflection = end["history"][1]
    dmax = max(range(len(t)), key=lambda k: deflection[k])
    # The contact ends when the force stays at zero: the last sample with force.
    contact = [k for k in range(len(t)) if force[k] > 1e3]
    impulse = sum(0.5 * (force[k] + force[k - 1]) * (t[k] - t[k - 1]) for k in range(1, len(t)))
    print(f"peak impact force {force[peak] / 1e3:.0f} kN at {t[peak] * 1e3:.3f} ms; impulse {impulse:.0f} N s "
          f"(impactor momentum {2 * e0 / IMPACT_SPEED:.0f} N s at {IMPACT_SPEED} m/s)")
    if contact:
        print(f"contact from {t[contact[0]] * 1e3:.2f} to {t[contact[-1]] * 1e3:.2f} ms")
    print(f"largest midspan deflection {deflection[dmax] * 1e3:.1f} mm at {t[dmax] * 1e3:.1f} ms; "
          f"impactor travel {max(head) * 1e3:.1f} mm")
    through = max(head) > args.height
    settled = end["settled"]
    if through:
        print(f"the impactor went through the beam: it travelled {max(head) * 1e3:.0f} mm (beam {args.height * 1e3:.0f} mm "
              f"high); the bars keep {residual * 1e3:.1f} mm, which is not the test's residual deflection")
    elif not settled:
        print(f"the beam has not settled: the bars moved {spread * 1e3:.1f} mm over the last {args.settle * 1e3:.0f} ms, "
              f"to {residual * 1e3:.1f} mm on average, and the impactor moves down at {head_speed:.2f} m/s "
              f"({(head_speed / IMPACT_SPEED) ** 2 * 100:.1f} % of the energy it brought)")
    else:
        print(f"impactor speed at the end {head_speed:+.2f} m/s (down > 0)" +
              (f": it still sinks into the crushed top, {(max(head) - residual) * 1e3:.0f} mm into the beam" if head_speed > 0.1 else ""))
        print(f"residual deflection {residual * 1e3:.1f} mm over the last {args.settle * 1e3:.0f} ms "
              f"(spread {spread * 1e3:.2f} mm), test {args.residual * 1e3:.0f} mm: "
              f"{(residual / args.residual - 1) * 100:+.0f} %")
    print(f"energy: brought {e0:.0f} J + work {work[-1]:.0f} J; at the end kinetic {kinetic[-1]:.0f} J, "
          f"elastic {elastic[-1]:.0f} J, dissipated {dissipated[-1]:.0f} J ({dissipated[-1] / (e0 + work[-1]) * 100:.0f} %)")
    if fracture and friction:
        rest = dissipated[-1] - fracture[-1] - friction[-1] - fe_friction[-1] - plastic[-1] - bond[-1]
        print(f"dissipated: fracture of the links {fracture[-1]:.0f} J, DE-DE friction {friction[-1]:.0f} J, "
              f"DE-FE friction {fe_friction[-1]:.0f} J, steel plasticity {plastic[-1]:.0f} J, bond {bond[-1]:.0f} J; "
              f"not accounted for {rest:.0f} J ({rest / (e0 + work[-1]) * 100:.1f} % of what was brought)")
        share = b["unaccounted_share"]
        worst = max(range(len(t)), key=lambda k: abs(share[k]))
        print(f"largest share not accounted for over the run: {share[worst] * 100:+.1f} % at {t[worst] * 1e3:.1f} ms")
    # The test's bars did not break; summary.json says whether the run's did.
    try:
        parts = json.loads((d / "summary.json").read_text())["result"]["fe_parts"]
    except (OSError, KeyError, ValueError):
        parts = []
    bars = [p for p in parts if "broken_elements" in p]
    broken = [f"{p['name']} ({p['broken_elements']} element{'s' if p['broken_elements'] > 1 else ''})"
              for p in bars if p["broken_elements"]]
    if broken:
        print("bars broken (axis past failure_strain, or face past bend_failure_strain): " + ", ".join(broken)
              + "; the test's bars did not break")
    elif bars:
        face = max(p.get("largest_face_strain", 0) for p in bars)
        print(f"no bar broken; the largest plastic strain {max(p['largest_plastic_strain'] for p in bars) * 100:.2f} %, "
              f"the largest face strain {face * 100:.2f} %")

    fig, ax = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    ms = [x * 1e3 for x in t]
    ax[0].plot(ms, [f / 1e3 for f in force], lw=0.8)
    ax[0].set_ylabel("impact force [kN]")
    ax[1].plot(ms, [x * 1e3 for x in deflection], label="midspan, bottom bars")
    ax[1].plot(ms, [x * 1e3 for x in head], "--", lw=0.8, label="impactor travel")
    ax[1].axhspan(0.85 * args.residual * 1e3, 1.15 * args.residual * 1e3, color="0.85",
                  label=f"test: residual {args.residual * 1e3:.0f} mm +-15 %")
    ax[1].set_ylabel("deflection [mm]")
    ax[1].legend(fontsize=8)
    ax[2].plot(ms, [e0 + w for w in work], "k:", label="brought (impactor + work)")
    ax[2].plot(ms, kinetic, label="kinetic")
    ax[2].plot(ms, elastic, label="elastic")
    ax[2].plot(ms, dissipated, label="dissipated (all but kinetic and elastic)")
    if fracture and friction:
        ax[2].plot(ms, fracture, "--", label="of it: fracture of the links")
        ax[2].plot(ms, friction, "--", label="of it: DE-DE friction")
        ax[2].plot(ms, fe_friction, "--", label="of it: DE-FE friction")
        ax[2].plot(ms, plastic, "--", label="of it: steel plasticity")
        ax[2].plot(ms, bond, "--", label="of it: bond")
    ax[2].set_ylabel("energy [J]")
    ax[2].set_xlabel("time [ms]")
    ax[2].legend(fontsize=8)
    for x in ax:
        x.grid(alpha=0.3)
    fig.suptitle("RC beam under impact: the impactor went through the beam" if through else
                 f"RC beam under impact: not settled, the bars at {residual * 1e3:.1f} mm at the end" if not settled else
                 f"RC beam under impact: residual deflection {residual * 1e3:.1f} mm (test {args.residual * 1e3:.0f} mm)")
    fig.tight_layout()
    out = d.parent / (d.name + "-impact.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
