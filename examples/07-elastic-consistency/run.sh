#!/usr/bin/env bash
# The seed's consistency study (Tables 1 and 2, Figs. 5 and 6): identify
# alpha, beta, gamma on sample 4, apply them to samples 2..9 in compression
# (E, nu) and to cubes 2..9 in pure shear (G). About 10 minutes on 2 cores.
# Writes results/07-elastic-consistency/{table.md,consistency.png}.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/07-elastic-consistency"
out="${DEMIX_RESULTS:-$root/results}/07-elastic-consistency"
demix="$root/build/demix"
mkdir -p "$out"
"$demix" calibrate "$here/compression.toml" --set title='"calibration, sample 4"' -o "$out/calibration"
cal="calibration=\"$out/calibration/calibration.toml\""
for n in 2 3 4 5 6 7 8 9; do
  "$demix" run "$here/compression.toml" --set "geometry.tets_per_edge=$n" --set "material.$cal" \
    --set "title=\"compression, sample $n\"" -o "$out/compression-$n"
  "$demix" run "$here/shear.toml" --set "geometry.tets_per_edge=$n" --set "material.$cal" \
    --set "title=\"pure shear, cube $n\"" -o "$out/shear-$n"
done
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/plot_consistency.py" "$out"
