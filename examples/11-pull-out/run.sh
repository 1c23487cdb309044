#!/usr/bin/env bash
# Identify lambda_a on the HA12 and HA8 pull-outs (demix calibrate, about
# 3.5 min on 2 cores), then pull both bars out with the lambda_a identified
# and compare their bond-slip curves with fib MC2010's (plot_pullout.py).
# --quick pulls the HA12 bar alone with the bundled lambda_a (35 s).
# Writes results/11-pull-out/; DEMIX_RESULTS moves results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/11-pull-out"
out="${DEMIX_RESULTS:-$root/results}/11-pull-out"
demix="$root/build/demix"
py="${DEMIX_PYTHON:-/usr/bin/python3}"
mkdir -p "$out"
if [[ "${1:-}" == "--quick" ]]; then
  "$demix" run "$here/ha12.toml" -o "$out/ha12"
  "$py" "$root/scripts/plot_pullout.py" "$out/ha12"
  exit 0
fi
identified() {  # the lambda_a of a calibration.toml
  "$py" -c 'import sys, tomllib; print(tomllib.load(open(sys.argv[1], "rb"))["bond"]["interaction_factor"])' "$1"
}
"$demix" calibrate "$here/ha12.toml" -o "$out/ha12-calibration"
"$demix" calibrate "$here/ha8.toml" -o "$out/ha8-calibration"
"$demix" run "$here/ha12.toml" --set "fem.bond.interaction_factor=$(identified "$out/ha12-calibration/calibration.toml")" \
  -o "$out/ha12"
"$py" "$root/scripts/plot_pullout.py" "$out/ha12"
"$demix" run "$here/ha8.toml" --set "fem.bond.interaction_factor=$(identified "$out/ha8-calibration/calibration.toml")" \
  -o "$out/ha8"
"$py" "$root/scripts/plot_pullout.py" "$out/ha8" --diameter 0.008 --bonded 0.04 --s3 0.005
