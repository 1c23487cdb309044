#!/usr/bin/env bash
# The resolution study: square prisms of sections 3 to 29 Rmax (length
# twice the section, and four times for two of them), one packing size and
# one parameter set, in quasi-static compression; then the table and the
# figure (results/14-resolution/{table.md,resolution.png}). About 6 minutes
# on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/14-resolution"
out="${DEMIX_RESULTS:-$root/results}/14-resolution"
demix="$root/build/demix"
mkdir -p "$out"
run() {  # section, length
  local name="a${1}-l${2}"
  [ -f "$out/$name/summary.json" ] && return 0
  "$demix" run "$here/compression.toml" --set "geometry.size=[$1,$1,$2]" \
    --set "title=\"prism $1 x $1 x $2 m\"" -o "$out/$name"
}
for a in 0.03 0.05 0.075 0.1 0.15 0.2 0.3; do
  run "$a" "$(awk "BEGIN{print 2*$a}")"
done
run 0.05 0.2
run 0.1 0.4
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/plot_resolution.py" "$out"
