#!/usr/bin/env bash
# Identify alpha, beta, gamma and xi for the plate's packing (identify.toml),
# then xi again on the notched plate in pure tension (tension.toml), then C0
# for the concrete's compressive strength with that xi (compression.toml);
# search the largest shear force Ps the plate holds (phase 1 alone, top
# free, Ps = 10 to 35 kN, to 0.625 kN); run the load paths 4a (Ps = 5 kN),
# 4b (10 kN) and 4c (the seed's 27.5 kN, or the largest Ps held here if
# smaller) with 0.4 mm of top displacement; report where the cracks run
# (scripts/crack_paths.py) and draw their damage and u_y maps, both in the
# last frame in which the plate still holds Ps.
# About 30 minutes on 2 cores. Writes results/10-nooru-mohamed/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${DEMIX_RESULTS:-$root/results}/10-nooru-mohamed"
here="$root/examples/10-nooru-mohamed"
py="${DEMIX_PYTHON:-/usr/bin/python3}"
demix="$root/build/demix"
mkdir -p "$out"
[[ "$out/identification/calibration.toml" -nt "$here/identify.toml" ]] ||
  "$demix" calibrate "$here/identify.toml" -o "$out/identification"

# xi again, on the notched plate in pure tension (tension.toml), for the
# same G_F: the cube reaches it with a smaller xi because its whole section
# softens before one crack runs; through the plate's ligament that xi gives
# much less (docs/notes/nooru-mohamed.md).
notched="$out/identification-notched/calibration.toml"
[[ "$notched" -nt "$out/identification/calibration.toml" && "$notched" -nt "$here/tension.toml" ]] ||
  "$demix" calibrate "$here/tension.toml" \
    --set "material.calibration=\"$out/identification/calibration.toml\"" -o "$out/identification-notched"

# C0 for the compressive strength, with that xi: with the seed's C0 the band
# that takes the plate apart at large Ps is one of links broken in shear
# (docs/notes/nooru-mohamed.md). Its calibration file carries T, C0 and xi.
strength="$out/identification-compression/calibration.toml"
[[ "$strength" -nt "$notched" && "$strength" -nt "$here/compression.toml" ]] ||
  "$demix" calibrate "$here/compression.toml" --set "material.calibration=\"$notched\"" \
    -o "$out/identification-compression"
cal="material.calibration=\"$strength\""

# A copy of the scenario with shear force $1 [N], label $2, top displacement $3 [m].
variant() {
  sed -e "s/force = \[5e3, 0, 0\]/force = [$1, 0, 0]/" -e "s/path 4a (Ps = 5 kN)/$2/" \
    -e "s/displacement = \[0, 1.5e-4, 0\]/displacement = [0, $3, 0]/" \
    -e 's/^ramp = 3e-3/ramp = 8e-3/' -e 's/^duration = 4.5e-3/duration = 9.5e-3/' "$here/scenario.toml"
}

# Phase 1 alone: Ps up to $1 [N] in 1.2 ms, held to 3 ms, the top free in y
# (zero normal force) throughout. Held: the plate is one piece and the shear
# zone stayed short of its end stops (0.25 mm).
phase1() {
  variant "$1" "phase 1, Ps = $1 N" 0 | sed -e 's/^duration = 9.5e-3/duration = 3e-3/' -e 's/^force_until = 1.5e-3/force_until = 3e-3/' \
    > "$out/phase1-$1.toml"
  "$demix" run "$out/phase1-$1.toml" --set "$cal" --set output.frames=2 -o "$out/phase1-$1"
  "$py" - "$out/phase1-$1/summary.json" "$1" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))["result"]
share = r["largest_fragments"][0] / r["particles"]
travel = next(abs(z["force_travel"][0]) for z in r["zones"] if z["name"] == "left_upper")
held = share >= 0.95 and travel < 2e-4
print(f"phase 1, Ps = {sys.argv[2]} N: {r['fragments']} fragments, the largest {share:.3f} of the DEs; "
      f"shear travel {1e3 * travel:.3f} mm: {'held' if held else 'failed'}")
sys.exit(0 if held else 1)
EOF
}

# The largest Ps held: the seed's 27.5 kN among steps of 5 and 2.5 kN up to
# 35 kN, then two halvings of the step between the last force held and the
# first that failed.
held=0 failed=0
for ps in 10000 15000 20000 25000 27500 30000 32500 35000; do
  phase1 "$ps" || { failed=$ps; break; }
  held=$ps
done
[[ "$held" != 0 ]] || { echo "the plate holds none of the forces tried" >&2; exit 1; }
if [[ "$failed" != 0 ]]; then
  for _ in 1 2; do
    mid=$(( (held + failed) / 2 ))
    if phase1 "$mid"; then held=$mid; else failed=$mid; fi
  done
  echo "largest Ps held: $held N (fails at $failed N)"
else
  echo "largest Ps held: $held N (all forces tried held)"
fi

variant 5e3 "path 4a (Ps = 5 kN)" 4e-4 > "$out/scenario-4a.toml"
variant 10e3 "path 4b (Ps = 10 kN)" 4e-4 > "$out/scenario-4b.toml"
ps4c=$(( held < 27500 ? held : 27500 ))  # the seed's 27.5 kN if the plate holds it
variant "$ps4c" "path 4c (Ps = $ps4c N)" 4e-4 > "$out/scenario-4c.toml"
for p in 4a 4b 4c; do
  "$demix" run "$out/scenario-$p.toml" --set "$cal" --set output.frames=20 -o "$out/$p"
  "$py" "$root/scripts/crack_paths.py" "$out/$p"
  # Drawn at the frame the crack paths were read from: the last that still holds Ps.
  frame=$("$py" -c 'import json, sys; print(int(json.load(open(sys.argv[1]))["frame"][8:13]))' "$out/$p/cracks.json")
  "$py" "$root/scripts/plot_damage.py" "$out/$p" 0.025 "$out/$p/damage.png" "$frame"
done
