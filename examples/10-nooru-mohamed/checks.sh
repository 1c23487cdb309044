#!/usr/bin/env bash
# What does not set the largest Ps (docs/notes/nooru-mohamed.md): phase-1
# variants of scenario.toml with the cube's xi (identify.toml, through
# run.sh: run it first), with which the plate held 18.75 kN.
#  1. the shear side's displacement imposed (0.12 mm over 4 ms): the peak Ps;
#  2. Ps = 20 kN raised in 3.6 ms instead of 1.2 ms;
#  3. Ps = 20 kN through the L-shaped frames (frames.toml);
#  4. Ps = 20 kN with C0 = 11.3 MPa, and with Phi_i = 30, Phi_c = 35 deg;
#  5. the top held in y (the seed's zones with imposed displacement):
#     Ps = 26.25 and 27.5 kN, then path 4c at 26.25 kN;
#  6. the compressive strength of a cube of the plate's packing at
#     C0 = 6, 11.3 and 20 MPa;
#  7. Ps = 22.5 kN with xi = 20: the lead to the fracture energy;
#  8. with the notched plate's xi and the seed's C0, path 4c two other ways:
#     Ps = 25 kN, and the largest Ps with the shear side held where it is
#     from 1.5 ms (as the seed's zones of imposed displacement would hold it);
#  9. path 4c as run.sh runs it, but with the seed's C0 = 6 MPa instead of
#     the identified one: the band of links broken in shear;
# 10. path 4c at the largest Ps run.sh found (31.875 kN), identified C0;
# 11. path 4c and the largest Ps with C0 = 9.798 MPa (sigma_c = 34.4 MPa on
#     the cube, instead of the estimated 39.6 MPa).
# About 45 minutes on 2 cores. Writes results/10-nooru-mohamed/checks/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/10-nooru-mohamed"
out="$root/results/10-nooru-mohamed/checks"
py="${DEMIX_PYTHON:-/usr/bin/python3}"
demix="$root/build/demix"
calfile="$root/results/10-nooru-mohamed/identification/calibration.toml"
[[ -f "$calfile" ]] || { echo "$calfile is missing: run examples/10-nooru-mohamed/run.sh first" >&2; exit 1; }
cal="material.calibration=\"$calfile\""
mkdir -p "$out"

# Phase 1 alone (3 ms, the top free) at shear force $1 [N], from scenario.toml.
phase1() {
  sed -e "s/force = \[5e3, 0, 0\]/force = [$1, 0, 0]/" -e 's/^duration = 4.5e-3/duration = 3e-3/' \
    -e 's/^force_until = 1.5e-3/force_until = 3e-3/' -e 's/^start = 1.5e-3/start = 3e-3/' "$here/scenario.toml"
}
# The result of run $1: fragments, the shear side's travel, the top's lift, the peak Ps.
report() {
  "$py" - "$out/$1" <<'EOF'
import csv, json, sys
d = sys.argv[1]
name = d.rsplit("/", 1)[1]
r = json.load(open(d + "/summary.json"))["result"]
if "peak_stress" in r:
    print(f"{name}: compressive strength {-r['peak_stress'] / 1e6:.1f} MPa")
    sys.exit(0)
z = {z["name"]: z["force_travel"] for z in r["zones"]}
rows = list(csv.DictReader(open(d + "/series.csv")))
key = "left_upper_fx" if "left_upper" in z else "upper_frame_fx"
side = z["left_upper"] if "left_upper" in z else z["upper_frame"]
lift = (z["top"] if "top" in z else side)[1]
line = (f"{name}: {r['fragments']} fragments, the largest {r['largest_fragments'][0] / r['particles']:.3f} of the DEs; "
        f"peak Ps {max(float(x[key]) for x in rows) / 1e3:.2f} kN; shear travel {1e3 * abs(side[0]):.3f} mm; "
        f"top lift {1e3 * lift:.3f} mm")
print(line)
EOF
}
run() { "$demix" run "$2" --set "$cal" --set output.frames="${3:-2}" -o "$out/$1" > "$out/$1.log"; report "$1"; }

# 1. Displacement-controlled shear.
phase1 5e3 | sed -e 's/^duration = 3e-3/duration = 4e-3/' -e 's/^force_until = 3e-3/force_until = 4e-3/' \
  -e 's/^start = 3e-3/start = 4e-3/' -e 's/^force = \[5e3, 0, 0\]/displacement = [1.2e-4, 0, 0]/' \
  -e 's/^ramp = 1.2e-3/ramp = 4e-3/' -e '/^stroke = /d' > "$out/displacement.toml"
run displacement "$out/displacement.toml" 8
# 2. A three times slower rise of Ps.
phase1 20e3 | sed -e 's/^ramp = 1.2e-3/ramp = 3.6e-3/' -e 's/^duration = 3e-3/duration = 5e-3/' \
  -e 's/^force_until = 3e-3/force_until = 5e-3/' -e 's/^start = 3e-3/start = 5e-3/' > "$out/slow-20kN.toml"
run slow-20kN "$out/slow-20kN.toml"
# 3. The L-shaped frames.
sed -e "s/force = \[5e3, 0, 0\]/force = [20e3, 0, 0]/" -e 's/^duration = 9.5e-3/duration = 3e-3/' \
  -e 's/^force_until = 1.5e-3/force_until = 3e-3/' -e 's/^start = 1.5e-3/start = 3e-3/' "$here/frames.toml" > "$out/frames-20kN.toml"
run frames-20kN "$out/frames-20kN.toml"
# 4. A larger cohesion.
phase1 20e3 | sed -e 's/^cohesion = 6e6/cohesion = 11.3e6/' > "$out/c0-11.3-20kN.toml"
run c0-11.3-20kN "$out/c0-11.3-20kN.toml"
"$demix" run "$out/c0-11.3-20kN.toml" --set "$cal" --set material.cohesion=6e6 --set material.friction_angle=30 \
  --set material.contact_friction_angle=35 --set output.frames=2 -o "$out/friction-30-35-20kN" > "$out/friction-30-35-20kN.log"
report friction-30-35-20kN
# 5. The top held in y while Ps rises; then path 4c from there.
held_top() { sed -e '/^force = \[0, 0, 0\]/d' -e '/^force_components = "y"/d' -e '/^force_until/d'; }
for ps in 26.25e3 27.5e3; do
  phase1 "$ps" | held_top > "$out/held-top-$ps.toml"
  run "held-top-$ps" "$out/held-top-$ps.toml"
done
sed -e "s/force = \[5e3, 0, 0\]/force = [26.25e3, 0, 0]/" -e 's/displacement = \[0, 1.5e-4, 0\]/displacement = [0, 4e-4, 0]/' \
  -e 's/^ramp = 3e-3/ramp = 8e-3/' -e 's/^duration = 4.5e-3/duration = 9.5e-3/' "$here/scenario.toml" | held_top > "$out/held-top-4c.toml"
run held-top-4c "$out/held-top-4c.toml" 20
"$py" "$root/scripts/crack_paths.py" "$out/held-top-4c"
# 6. Compressive strength of the plate's concrete (identify.toml's cube, to failure).
sed -e 's/^strain = 1e-4/strain = 4e-3/' -e 's/^transits = 20/transits = 60/' -e '/^\[calibration\]/,/^fracture_strain/d' \
  "$here/identify.toml" > "$out/compression.toml"
for c0 in 6e6 11.3e6 20e6; do
  "$demix" run "$out/compression.toml" --set "$cal" --set material.cohesion="$c0" --set output.frames=2 \
    -o "$out/compression-C0-$c0" > "$out/compression-C0-$c0.log"
  report "compression-C0-$c0"
done
# 7. A longer softening.
sed -e 's/^softening = .*/softening = 20/' "$calfile" > "$out/calibration-xi-20.toml"
phase1 22.5e3 > "$out/xi-20-22.5kN.toml"
"$demix" run "$out/xi-20-22.5kN.toml" --set "material.calibration=\"$out/calibration-xi-20.toml\"" --set output.frames=2 \
  -o "$out/xi-20-22.5kN" > "$out/xi-20-22.5kN.log"
report xi-20-22.5kN
# 8. Path 4c below the largest Ps, and with the shear side held from 1.5 ms.
notched="$root/results/10-nooru-mohamed/identification-notched/calibration.toml"
path4c="$root/results/10-nooru-mohamed/scenario-4c.toml"
sed -e 's/^force = \[[1-9][0-9.e]*, 0, 0\]/force = [25e3, 0, 0]/' "$path4c" > "$out/4c-25kN.toml"
sed -e 's/^stroke = 2.5e-4.*/&\nforce_until = 1.5e-3/' "$path4c" > "$out/4c-shear-held.toml"
for p in 4c-25kN 4c-shear-held; do
  "$demix" run "$out/$p.toml" --set "material.calibration=\"$notched\"" --set output.frames=20 -o "$out/$p" > "$out/$p.log"
  report "$p"
  "$py" "$root/scripts/crack_paths.py" "$out/$p"
  frame=$("$py" -c 'import json, sys; print(int(json.load(open(sys.argv[1]))["frame"][8:13]))' "$out/$p/cracks.json")
  "$py" "$root/scripts/plot_damage.py" "$out/$p" 0.025 "$out/$p/damage.png" "$frame"
done
# 9. The seed's C0 on path 4c (the notched plate's calibration file: T, xi and C0 = 6 MPa).
"$demix" run "$path4c" --set "material.calibration=\"$notched\"" --set output.frames=20 -o "$out/4c-seed-c0" \
  > "$out/4c-seed-c0.log"
report 4c-seed-c0
"$py" "$root/scripts/crack_paths.py" "$out/4c-seed-c0"
# 10. Path 4c at the largest Ps held with the identified C0.
strength="$root/results/10-nooru-mohamed/identification-compression/calibration.toml"
sed -e 's/^force = \[[1-9][0-9.e]*, 0, 0\]/force = [31875, 0, 0]/' "$path4c" > "$out/4c-largest.toml"
"$demix" run "$out/4c-largest.toml" --set "material.calibration=\"$strength\"" --set output.frames=20 \
  -o "$out/4c-largest" > "$out/4c-largest.log"
report 4c-largest
"$py" "$root/scripts/crack_paths.py" "$out/4c-largest"
# 11. A smaller C0: 9.798 MPa (the strength stage's second test), path 4c and
# phase 1 at 28.75 to 31.25 kN as run.sh runs it.
sed -e 's/^cohesion = .*/cohesion = 9.798e6/' "$strength" > "$out/calibration-c0-9.8.toml"
"$demix" run "$path4c" --set "material.calibration=\"$out/calibration-c0-9.8.toml\"" --set output.frames=20 \
  -o "$out/4c-c0-9.8" > "$out/4c-c0-9.8.log"
report 4c-c0-9.8
"$py" "$root/scripts/crack_paths.py" "$out/4c-c0-9.8"
for ps in 28.75e3 30e3 31.25e3; do
  sed -e "s/^force = \[27500, 0, 0\]/force = [$ps, 0, 0]/" "$root/results/10-nooru-mohamed/phase1-27500.toml" \
    > "$out/c0-9.8-$ps.toml"
  "$demix" run "$out/c0-9.8-$ps.toml" --set "material.calibration=\"$out/calibration-c0-9.8.toml\"" \
    --set output.frames=2 -o "$out/c0-9.8-$ps" > "$out/c0-9.8-$ps.log"
  report "c0-9.8-$ps"
done
