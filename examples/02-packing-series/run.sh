#!/usr/bin/env bash
# Pads samples 1..9 and writes results/02-packing-series/{table.md,series.png}.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/results/02-packing-series"
mkdir -p "$out"
for n in 1 2 3 4 5 6 7 8 9; do
  "$root/build/demix" pack "$root/examples/02-packing-series/scenario.toml" \
    --set "geometry.tets_per_edge=$n" --set "title=\"sample $n\"" -o "$out/sample-$n"
done
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/plot_series.py" "$out"
