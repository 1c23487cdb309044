#!/usr/bin/env bash
# Calibrate alpha, beta, gamma on sample 4, then run the Brazilian test with
# rigid platens (about one minute) and with FE bearing strips (about six
# minutes on 2 cores), and report sigma_t and the split of the second.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/results/08-brazilian-test"
"$root/build/demix" calibrate "$root/examples/07-elastic-consistency/compression.toml" -o "$out/calibration"
"$root/build/demix" run "$root/examples/08-brazilian-test/scenario.toml" \
  --set "material.calibration=\"$out/calibration/calibration.toml\"" -o "$out/run"
"$root/build/demix" run "$root/examples/08-brazilian-test/fe-strips.toml" \
  --set "material.calibration=\"$out/calibration/calibration.toml\"" -o "$out/fe-strips"
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/brazilian_split.py" "$out/fe-strips"
