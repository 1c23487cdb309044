#!/usr/bin/env bash
# Calibrate alpha, beta, gamma on sample 4 (E = 30 GPa, nu = 0.2), then
# compress sample 3 to failure. About a minute on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/results/09-compression-failure"
"$root/build/demix" calibrate "$root/examples/07-elastic-consistency/compression.toml" -o "$out/calibration"
"$root/build/demix" run "$root/examples/09-compression-failure/scenario.toml" \
  --set "material.calibration=\"$out/calibration/calibration.toml\"" -o "$out/run"
