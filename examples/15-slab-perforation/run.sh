#!/usr/bin/env bash
# The slab case in one command: the IRIS_2010 slab at mesh 1 (about 0.58
# million DEs) struck at 135 m/s, its figures (plot_perforation.py) and the
# empirical formulas' references (perforation_formulas.py). Writes
# results/15-slab-perforation/case/ (slab.txt, slab-missile.png,
# slab-damage.png, formulas.txt); DEMIX_RESULTS moves results/.
# `--quick` runs the 0.4-scale slab at 135 m/s instead (about 2 min).
# `--mesh2` runs slab.toml at the RC beam's mesh 2 sizes (about 1.4
# million DEs; hours on 2 cores) into case/slab-mesh2, with its figures.
# `--sensitivity` runs the 0.4-scale slab at 135 m/s with the contact
# friction at the RC beam's 38.66 deg, without the strain-rate laws, without compaction,
# at 200 and 50 m/s, and at the spectral step (0.5 and 0.65 of it,
# dem.time_step_bound), and with the concrete identified on a direct
# tension (calibration-direct-tension.toml), 1.2 ms each, and writes
# sensitivity.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/15-slab-perforation"
out="${DEMIX_RESULTS:-$root/results}/15-slab-perforation/case"
demix="$root/build/demix"
python="${DEMIX_PYTHON:-/usr/bin/python3}"
[[ -x "$demix" ]] || { echo "run.sh: $demix not found: build demix first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"
figures() {  # the figures of run $1
  "$python" "$root/scripts/plot_perforation.py" "$out/$1" --out "$out/$1" --json "$out/$1.json" | tee "$out/$1.txt"
}
# A copy of reduced.toml with its relative paths made absolute, edited by sed $2 (if given).
variant() {
  local edits=(-e "s|\"\\.\\./|\"$here/../|g")
  [[ $# -gt 1 ]] && edits+=(-e "$2")
  sed "${edits[@]}" "$here/reduced.toml" > "$out/$1.toml"
}
if [[ "${1:-}" == "--quick" ]]; then
  "$demix" run "$here/reduced.toml" -o "$out/reduced"
  figures reduced
  exit 0
fi
if [[ "${1:-}" == "--mesh2" ]]; then
  "$demix" run "$here/slab.toml" -o "$out/slab-mesh2" --set packing.rmin=0.0026 --set packing.rmax=0.0079
  figures slab-mesh2
  exit 0
fi
if [[ "${1:-}" == "--sensitivity" ]]; then
  runs=(base fric3866 norate nocompaction v200 v50 spectral50 spectral65 directtension)
  variant base
  variant fric3866 's/^contact_friction_angle = 15 .*/contact_friction_angle = 38.66/'
  variant norate '/^strain_rate_\|^cohesion_strain_rate_/d'
  variant nocompaction '/^compaction_/d'
  variant v200 's/velocity = \[0, 0, -135\]/velocity = [0, 0, -200]/'
  variant v50 's/velocity = \[0, 0, -135\]/velocity = [0, 0, -50]/'
  variant spectral50 's/^time_step_safety = 0.65.*/time_step_safety = 0.5\ntime_step_bound = "spectral"/'
  variant spectral65 's/^time_step_safety = 0.65.*/time_step_safety = 0.65\ntime_step_bound = "spectral"/'
  variant directtension "s|^calibration = .*13-beam-impact/calibration.toml\".*|calibration = \"$here/calibration-direct-tension.toml\"|"
  {
    echo "| run | perforated | residual speed [m/s] | travel [mm] | fracture [kJ] | friction [kJ] | balance |"
    echo "|---|---|---|---|---|---|---|"
  } > "$out/sensitivity.md"
  for r in "${runs[@]}"; do
    "$demix" run "$out/$r.toml" -o "$out/$r" --set loading.duration=1.2e-3 --set output.frames=1 \
      --set output.samples=120 > "$out/$r.log" 2>&1
    figures "$r" > /dev/null
    "$python" - "$out/$r.json" "$r" >> "$out/sensitivity.md" <<'PY'
import json, sys
f = json.load(open(sys.argv[1])); e = f["energy"]
print(f"| {sys.argv[2]} | {'yes' if f['perforated'] else 'no'} | {f['residual_speed']:.1f} | {1e3 * f['travel']:.0f} | "
      f"{e['fracture'] / 1e3:.2f} | {e['friction'] / 1e3:.2f} | {100 * e['balance_error']:+.2f} % |")
PY
  done
  cat "$out/sensitivity.md"
  exit 0
fi
"$demix" run "$here/slab.toml" -o "$out/slab"
figures slab
"$python" "$root/scripts/perforation_formulas.py" --mass 47.5 --diameter 0.168 --thickness 0.25 --fc 33e6 \
  --rebar-ratio 0.35 --speed 135 | tee "$out/formulas.txt"
