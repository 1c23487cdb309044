#!/usr/bin/env bash
# Calibrate alpha, beta, gamma on sample 4, run the Brazilian test with rigid
# platens (about one minute), identify T for sigma_t = 3.3 MPa with the FE
# bearing strips from the seed's T = 2.3 MPa (three or four tests of about
# five minutes on 2 cores), then run that test with the identified T and
# report sigma_t and the split.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/results/08-brazilian-test"
"$root/build/demix" calibrate "$root/examples/07-elastic-consistency/compression.toml" -o "$out/calibration"
"$root/build/demix" run "$root/examples/08-brazilian-test/scenario.toml" \
  --set "material.calibration=\"$out/calibration/calibration.toml\"" -o "$out/run"
"$root/build/demix" calibrate "$root/examples/08-brazilian-test/fe-strips.toml" \
  --set "material.calibration=\"$out/calibration/calibration.toml\"" \
  --set material.tensile_strength=2.3e6 --set material.cohesion=4.5e6 -o "$out/identify-T"
"$root/build/demix" run "$root/examples/08-brazilian-test/fe-strips.toml" \
  --set "material.calibration=\"$out/identify-T/calibration.toml\"" -o "$out/fe-strips"
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/brazilian_split.py" "$out/fe-strips"
