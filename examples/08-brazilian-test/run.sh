#!/usr/bin/env bash
# Calibrate alpha, beta, gamma on sample 4; run the Brazilian test with rigid
# platens (about one minute); identify xi and T for the FE-strip cylinder's
# packing: xi on a notched prism in tension for the concrete's G_F
# (notched.toml, tests of about a minute) with fe-strips.toml's T, then T
# for sigma_t = 3.3 MPa with the FE bearing strips and that xi (tests of
# about 5 minutes), then xi again with that T and, if it moved, T again;
# run the test with the result and report sigma_t and the split. About 20
# minutes on 2 cores. --quick runs the FE-strip test alone, on alpha, beta,
# gamma identified anew and fe-strips.toml's own T and xi (the result of
# the identification). DEMIX_RESULTS moves results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/08-brazilian-test"
out="${DEMIX_RESULTS:-$root/results}/08-brazilian-test"
demix="$root/build/demix"
py="${DEMIX_PYTHON:-/usr/bin/python3}"
cal() { printf 'material.calibration="%s"' "$1/calibration.toml"; }
tests() { "$py" -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["tests"]))' "$1/summary.json"; }
"$demix" calibrate "$root/examples/07-elastic-consistency/compression.toml" -o "$out/calibration"
if [[ "${1:-}" == "--quick" ]]; then
  "$demix" run "$here/fe-strips.toml" --set "$(cal "$out/calibration")" -o "$out/fe-strips"
  "$py" "$root/scripts/brazilian_split.py" "$out/fe-strips"
  exit 0
fi
"$demix" run "$here/scenario.toml" --set "$(cal "$out/calibration")" -o "$out/run"
# G_F grows as xi T^2, and sigma_t with T and a little with xi.
"$demix" calibrate "$here/notched.toml" --set "$(cal "$out/calibration")" -o "$out/xi-1"
"$demix" calibrate "$here/fe-strips.toml" --set "$(cal "$out/xi-1")" -o "$out/T-1"
"$demix" calibrate "$here/notched.toml" --set "$(cal "$out/T-1")" -o "$out/xi-2"
final="$out/T-1"
if [[ "$(tests "$out/xi-2")" != 1 ]]; then  # the new T moved G_F out of its tolerance
  "$demix" calibrate "$here/fe-strips.toml" --set "$(cal "$out/xi-2")" -o "$out/T-2"
  final="$out/T-2"
fi
echo "identified: $final/calibration.toml"
"$demix" run "$here/fe-strips.toml" --set "$(cal "$final")" -o "$out/fe-strips"
"$py" "$root/scripts/brazilian_split.py" "$out/fe-strips"
