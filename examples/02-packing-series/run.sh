#!/usr/bin/env bash
# Pads samples 1..9 (1..5 with --quick) and writes
# results/02-packing-series/{table.md,series.png}; DEMIX_RESULTS moves results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${DEMIX_RESULTS:-$root/results}/02-packing-series"
last=9
if [[ "${1:-}" == "--quick" ]]; then last=5; fi
mkdir -p "$out"
for n in $(seq 1 "$last"); do
  "$root/build/demix" pack "$root/examples/02-packing-series/scenario.toml" \
    --set "geometry.tets_per_edge=$n" --set "title=\"sample $n\"" -o "$out/sample-$n"
done
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/plot_series.py" "$out"
