#!/usr/bin/env bash
# Identify alpha, beta, gamma, xi and C0 on sample 3 (identify.toml), then
# compress sample 3 and sample 4 to failure with them and check sigma_c
# against the seed's 33 MPa. About 3 minutes on 2 cores. --quick compresses
# sample 3 alone with the bundled calibration.toml (15 s). DEMIX_RESULTS
# moves results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/09-compression-failure"
out="${DEMIX_RESULTS:-$root/results}/09-compression-failure"
if [[ "${1:-}" == "--quick" ]]; then
  "$root/build/demix" run "$here/scenario.toml" -o "$out/sample-3"
  exit 0
fi
"$root/build/demix" calibrate "$here/identify.toml" -o "$out/calibration"
cal="material.calibration=\"$out/calibration/calibration.toml\""
"$root/build/demix" run "$here/scenario.toml" --set "$cal" -o "$out/sample-3"
"$root/build/demix" run "$here/scenario.toml" --set "$cal" --set geometry.tets_per_edge=4 \
  --set 'title="compression to failure, sample 4"' -o "$out/sample-4"
"${DEMIX_PYTHON:-/usr/bin/python3}" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
cal = json.load(open(f"{out}/calibration/summary.json"))
print(f"calibration: E = {cal['young_modulus_measured'] / 1e9:.2f} GPa, nu = {cal['poisson_ratio_measured']:.3f}, "
      f"xi = {cal['softening']:.3g} (G_f = {cal['fracture_energy_measured']:.0f} J/m^2), C0 = {cal['cohesion'] / 1e6:.1f} MPa")
for s in ("sample-3", "sample-4"):
    r = json.load(open(f"{out}/{s}/summary.json"))["result"]
    sc = abs(r["peak_stress"]) / 1e6
    print(f"{s}: {r['particles']} DEs, sigma_c = {sc:.1f} MPa ({100 * (sc / 33 - 1):+.1f} % against the seed's 33) "
          f"at a strain of {abs(r['strain_at_peak']):.2e}; {r['steps']} steps")
PY
