#!/usr/bin/env bash
# The main job on a bundled example: set-up, build, then mesh and pad the
# parallelepiped sample of the seed paper (4 tetrahedra per edge) and write
# its assembly, ParaView files, metrics and plots to results/<example>/.
#   scripts/run-example.sh [examples/NN-name]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
example="${1:-examples/01-sample-padding}"
"$root/scripts/build.sh"
name="$(basename "$example")"
mkdir -p "$root/results"
"$root/build/demix" --progress pack "$root/$example/scenario.toml" -o "$root/results/$name"
echo "open $root/results/$name/spheres.vtu in ParaView; figures: $root/results/$name/summary.json, *.png"
