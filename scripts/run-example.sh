#!/usr/bin/env bash
# The main job on a bundled example: set-up, build, then run it.
#   scripts/run-example.sh                  # sample 3 compressed to failure (about 15 s)
#   scripts/run-example.sh examples/NN-name # another example's scenario.toml
# A scenario with a [loading] test is simulated (demix run), one without is
# meshed and padded (demix pack); results go where its output.directory says.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
example="${1:-examples/09-compression-failure}"
scenario="$root/$example/scenario.toml"
[[ -f "$scenario" ]] || { echo "run-example: no $example/scenario.toml" >&2; exit 2; }
"$root/scripts/build.sh"
if grep -q '^test *=' "$scenario"; then
  "$root/build/demix" --progress run "$scenario"
else
  "$root/build/demix" --progress pack "$scenario"
fi
"${DEMIX_PYTHON:-/usr/bin/python3}" - "$scenario" <<'PY'
import json, os, sys, tomllib
scenario = sys.argv[1]
s = tomllib.load(open(scenario, "rb"))
out = os.path.normpath(os.path.join(os.path.dirname(scenario), s.get("output", {}).get("directory", "demix-out")))
j = json.load(open(os.path.join(out, "summary.json")))
print(f"\nresults in {out}/")
if j["command"] == "run" and "peak_stress" in j.get("result", {}):
    r = j["result"]
    print(f"  peak stress {abs(r['peak_stress']) / 1e6:.1f} MPa at a strain of {abs(r['strain_at_peak']):.2e}; "
          f"{r['broken_links']} of {r['links']} links broken ({r['broken_in_shear']} in shear); "
          f"{r['core_fragments']} core fragments, the largest {r['largest_core_fragments'][:3]} DEs")
    print(f"  curves.png: the stress-strain curve, rising to the peak and softening after it")
    print(f"  ParaView: open dem.pvd (spheres and links, one frame each {1e3 * j['result']['duration'] / s.get('output', {}).get('frames', 10):.2g} ms);"
          f" colour the spheres by 'damage'")
    print(f"  (0: all links intact, 1: all broken) and play the frames: damage starts in the body of the sample")
    print(f"  before the peak, spreads through it as the stress falls, and at the end most links are broken")
elif j["command"] == "pack":
    m = j["metrics"]
    print(f"  {m['count']} spheres, solid fraction {m['solid_fraction']:.3f}, coordination {m['coordination']:.2f}")
    print(f"  ParaView: open spheres.vtu (Glyph filter, sphere, scale by 'radius') beside mesh.vtu")
PY
