#!/usr/bin/env python3
"""Empirical references for a hard missile on a reinforced concrete slab,
independent of any code: penetration, scabbing and perforation thicknesses,
the ballistic limit and the residual speed.

    perforation_formulas.py --mass M --diameter D --thickness H --fc FC
                            [--density RHO] [--rebar-ratio R] [--nose flat]
                            [--speed V ...] [--plug-mass MP]

SI units (kg, m, Pa, m/s); --rebar-ratio in % (one face, one direction).
Prints, for each speed, the Modified NDRC penetration depth, the scabbing
and Degen's perforation thicknesses, and whether H is perforated; then the
ballistic limits (the speed at which each perforation thickness equals H,
and CEA-EDF's), and the residual speed after Recht and Ipson.

Sources, as docs/notes/iris-2010-sources.md records them:
- Modified NDRC (Kennedy 1976) penetration, SI form: G = 3.8e-5 N M /
  (d sqrt(fc)) (V/d)^1.8; x/d = 2 sqrt(G) for G <= 1, G + 1 beyond. Read in
  a thesis chapter citing Kennedy (1976); the constant checked against the
  imperial form (180 / sqrt(fc [psi])) to 0.1 %.
- Scabbing, and Degen (1980) perforation, with x from Modified NDRC:
  DOE-STD-3014, Appendix C (eqs. C-65, C-66, C-613, C-614).
- Nose factor N: 0.72 flat, 0.84 hemispherical, 1.0 blunt, 1.14 sharp, as
  codes implementing NDRC give them (not read in a primary source).
- CEA-EDF (Berriaud et al. 1978, Fullard et al. 1991) ballistic limit,
  V_p = 1.3 rho^(1/6) fc^(1/2) (p h^2 / (pi M))^(2/3) (r + 0.3)^(1/2),
  p the missile's perimeter, r the rebar ratio in %: as recalled from Li,
  Reid, Wen and Telford (2005), NOT checked in a source. Shown as such.
- Recht and Ipson (1963): V_r = a (V^2 - V_bl^2)^(1/2), a = M / (M + m_plug)
  for a rigid plug carried along (p = 2): the standard form, not read in
  the original here.
"""
import argparse
import math
import sys

NOSE = {"flat": 0.72, "hemispherical": 0.84, "blunt": 1.0, "sharp": 1.14}


def ndrc_penetration(mass, diameter, speed, fc, nose=0.72):
    """Modified NDRC penetration depth x [m] into a thick target."""
    g = 3.8e-5 * nose * mass / (diameter * math.sqrt(fc)) * (speed / diameter) ** 1.8
    return diameter * (2 * math.sqrt(g) if g <= 1 else g + 1)


def scabbing_thickness(x, diameter):
    """Modified NDRC scabbing thickness t_s [m] (DOE-STD-3014 C-65, C-66)."""
    r = x / diameter
    return diameter * (7.91 * r - 5.06 * r * r if r < 0.65 else 2.12 + 1.36 * r)


def degen_thickness(x, diameter):
    """Degen's perforation thickness t_p [m] (DOE-STD-3014 C-613, C-614).

    The quadratic holds for x/d <= 1.52 (t_p/d <= 2.65 there), the line beyond.
    """
    r = x / diameter
    return diameter * (2.2 * r - 0.3 * r * r if r <= 1.52 else 0.69 + 1.29 * r)


def limit_speed(thickness_of_speed, thickness, low=1.0, high=2000.0):
    """The speed at which a thickness that grows with speed equals `thickness`."""
    if thickness_of_speed(high) < thickness:
        return math.inf
    for _ in range(200):  # bisection: both formulas are monotone in V
        mid = 0.5 * (low + high)
        if thickness_of_speed(mid) < thickness:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


def degen_limit(mass, diameter, thickness, fc, nose=0.72):
    """Degen's ballistic limit [m/s]: the speed whose NDRC penetration gives a perforation thickness of
    `thickness`."""
    return limit_speed(lambda v: degen_thickness(ndrc_penetration(mass, diameter, v, fc, nose), diameter),
                       thickness)


def cea_edf_limit(mass, diameter, thickness, fc, density, rebar_ratio):
    """CEA-EDF ballistic limit [m/s] for a circular missile (as recalled, unchecked)."""
    perimeter = math.pi * diameter
    return (1.3 * density ** (1 / 6) * math.sqrt(fc) * (perimeter * thickness ** 2 / (math.pi * mass)) ** (2 / 3)
            * math.sqrt(rebar_ratio + 0.3))


def recht_ipson(speed, limit, mass, plug_mass=0.0):
    """Residual speed [m/s] of a missile carrying a rigid plug along (p = 2)."""
    if speed <= limit:
        return 0.0
    return mass / (mass + plug_mass) * math.sqrt(speed ** 2 - limit ** 2)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mass", type=float, required=True, help="missile mass [kg]")
    ap.add_argument("--diameter", type=float, required=True, help="missile diameter [m]")
    ap.add_argument("--thickness", type=float, required=True, help="slab thickness [m]")
    ap.add_argument("--fc", type=float, required=True, help="concrete compressive strength [Pa]")
    ap.add_argument("--density", type=float, default=2400.0, help="concrete density [kg/m^3]")
    ap.add_argument("--rebar-ratio", type=float, default=0.0, help="one face, one direction [%%]")
    ap.add_argument("--nose", choices=sorted(NOSE), default="flat")
    ap.add_argument("--speed", type=float, nargs="*", default=[], help="impact speeds [m/s]")
    ap.add_argument("--plug-mass", type=float, default=0.0, help="for Recht-Ipson's residual speed [kg]")
    a = ap.parse_args(argv)
    for name in ("mass", "diameter", "thickness", "fc", "density"):
        if not getattr(a, name) > 0:
            ap.error(f"--{name.replace('_', '-')} must be positive")
    n = NOSE[a.nose]
    x = lambda v: ndrc_penetration(a.mass, a.diameter, v, a.fc, n)  # noqa: E731
    print(f"missile {a.mass:g} kg, {1e3 * a.diameter:g} mm, {a.nose} nose (N = {n}); slab {1e3 * a.thickness:g} mm, "
          f"fc {a.fc / 1e6:g} MPa, {a.density:g} kg/m^3, rebar {a.rebar_ratio:g} % a face and direction")
    for v in a.speed:
        xv = x(v)
        tp = degen_thickness(xv, a.diameter)
        print(f"V = {v:g} m/s: NDRC penetration {1e3 * xv:.1f} mm, scabbing thickness "
              f"{1e3 * scabbing_thickness(xv, a.diameter):.1f} mm, Degen perforation thickness {1e3 * tp:.1f} mm: "
              f"{'perforated' if tp >= a.thickness else 'not perforated'}")
    degen = degen_limit(a.mass, a.diameter, a.thickness, a.fc, n)
    scab = limit_speed(lambda v: scabbing_thickness(x(v), a.diameter), a.thickness)
    cea = cea_edf_limit(a.mass, a.diameter, a.thickness, a.fc, a.density, a.rebar_ratio)
    print(f"scabbing limit (NDRC): {scab:.1f} m/s")
    print(f"ballistic limit: Degen {degen:.1f} m/s, CEA-EDF {cea:.1f} m/s (CEA-EDF's form not checked in a source)")
    for v in a.speed:
        print(f"V = {v:g} m/s: Recht-Ipson residual speed {recht_ipson(v, degen, a.mass, a.plug_mass):.1f} m/s "
              f"(Degen's limit), {recht_ipson(v, cea, a.mass, a.plug_mass):.1f} m/s (CEA-EDF's), plug "
              f"{a.plug_mass:g} kg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
