#!/usr/bin/env bash
# Calibrate alpha, beta, gamma on sample 4, run load paths 4a (Ps = 5 kN) and
# 4c (Ps = 27.5 kN), and draw their damage maps at mid-thickness.
# About two minutes on 2 cores. Writes results/10-nooru-mohamed/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/results/10-nooru-mohamed"
here="$root/examples/10-nooru-mohamed"
py="${DEMIX_PYTHON:-/usr/bin/python3}"
"$root/build/demix" calibrate "$root/examples/07-elastic-consistency/compression.toml" -o "$out/calibration"
cal="material.calibration=\"$out/calibration/calibration.toml\""
mkdir -p "$out"
sed -e 's/force = \[5e3, 0, 0\]/force = [27.5e3, 0, 0]/' -e 's/path 4a (Ps = 5 kN)/path 4c (Ps = 27.5 kN)/' \
  "$here/scenario.toml" > "$out/scenario-4c.toml"
"$root/build/demix" run "$here/scenario.toml" --set "$cal" -o "$out/4a"
"$root/build/demix" run "$out/scenario-4c.toml" --set "$cal" -o "$out/4c"
for p in 4a 4c; do "$py" "$root/scripts/plot_damage.py" "$out/$p" 0.025 "$out/$p/damage.png"; done
"$py" "$root/scripts/crack_paths.py" "$out/4a"
