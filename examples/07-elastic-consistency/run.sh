#!/usr/bin/env bash
# The seed's consistency study (Tables 1 and 2, Figs. 5 and 6): identify
# alpha, beta, gamma on sample 4, apply them to samples 2..9 in compression
# (E, nu) and to cubes 2..9 in pure shear (G). About 10 minutes on 2 cores;
# --quick stops at sample 5. Writes
# results/07-elastic-consistency/{table.md,consistency.png}; DEMIX_RESULTS
# moves results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/07-elastic-consistency"
out="${DEMIX_RESULTS:-$root/results}/07-elastic-consistency"
demix="$root/build/demix"
last=9
if [[ "${1:-}" == "--quick" ]]; then last=5; fi
mkdir -p "$out"
"$demix" calibrate "$here/compression.toml" --set title='"calibration, sample 4"' -o "$out/calibration"
cal="calibration=\"$out/calibration/calibration.toml\""
for n in $(seq 2 "$last"); do
  "$demix" run "$here/compression.toml" --set "geometry.tets_per_edge=$n" --set "material.$cal" \
    --set "title=\"compression, sample $n\"" -o "$out/compression-$n"
  "$demix" run "$here/shear.toml" --set "geometry.tets_per_edge=$n" --set "material.$cal" \
    --set "title=\"pure shear, cube $n\"" -o "$out/shear-$n"
done
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/plot_consistency.py" "$out"
