#!/usr/bin/env bash
# The tie in tension (tie.toml, about 2 min on 2 cores) and its figures
# (plot_tie.py: cracks, spacings against tie theory and the codes, bar
# stress and slip along the bar). Writes results/12-tie/ and
# results/12-tie-tie.png; DEMIX_RESULTS moves results/. --quick is the same.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${DEMIX_RESULTS:-$root/results}/12-tie"
"$root/build/demix" run "$root/examples/12-tie/tie.toml" -o "$out"
"${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/plot_tie.py" "$out"
