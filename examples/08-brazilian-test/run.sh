#!/usr/bin/env bash
# Calibrate alpha, beta, gamma on sample 4, then
# run the Brazilian test. About two minutes on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/results/08-brazilian-test"
"$root/build/demix" calibrate "$root/examples/07-elastic-consistency/compression.toml" -o "$out/calibration"
"$root/build/demix" run "$root/examples/08-brazilian-test/scenario.toml" \
  --set "material.calibration=\"$out/calibration/calibration.toml\"" -o "$out/run"
