#!/usr/bin/env bash
# The whole impact case in one command: the concrete identified on the
# beam's DE sizes, the strain-rate law fitted to CEB-FIP, the impact on the
# seed's two DE meshes with both (until settled, or 40 and 60 ms), their
# figures, the sensitivity table at 5 ms (strain-rate law on, off and on
# CEB-FIP MC90's tension curve, lambda_a, contact friction, contact
# damping, rolling resistance), and mesh 1 on three packings (scatter.md,
# scatter.png). Writes results/13-beam-impact/case/ (table.md, scatter.md,
# scatter.png, *-impact.png, *-plug.png, *-bars.png); DEMIX_RESULTS moves
# results/. 43 min on a 2-core AMD EPYC, 26 of them mesh 2 (README.md).
# `--quick` runs mesh 1 alone with the bundled calibration and strain-rate
# laws, until settled (about 3 min), with its figures. The strain-rate fit
# keeps its runs in strain-rate/runs and reuses those that the same demix
# binary made.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/examples/13-beam-impact"
out="${DEMIX_RESULTS:-$root/results}/13-beam-impact/case"
demix="$root/build/demix"
python="${DEMIX_PYTHON:-/usr/bin/python3}"
duration=40e-3
duration2=60e-3  # mesh 2 settles at 48-54 ms
[[ -x "$demix" ]] || { echo "run.sh: $demix not found: build demix first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"
figures() {  # the figures of run $1
  "$python" "$root/scripts/plot_impact.py" "$out/$1" | tee "$out/$1.txt"
  "$python" "$root/scripts/plug_angle.py" "$out/$1" --out "$out/$1-plug.png" | tee -a "$out/$1.txt"
  "$python" "$root/scripts/bar_profile.py" "$out/$1" --out "$out/$1-bars.png" | tee -a "$out/$1.txt"
}
if [[ "${1:-}" == "--quick" ]]; then
  "$demix" run "$here/impact.toml" --set "loading.duration=$duration" -o "$out/mesh1"
  figures mesh1
  exit 0
fi

# 1. The concrete on the beam's DE sizes, and the strain-rate law.
"$demix" calibrate "$here/identify.toml" -o "$out/calibration"
"$python" "$root/scripts/fit_strain_rate.py" -o "$out/strain-rate" --demix "$demix"
sets=(--set "material.calibration=\"$out/calibration/calibration.toml\"")
while IFS= read -r kv; do sets+=(--set "$kv"); done < <("$python" - "$out/strain-rate/fit.toml" <<'EOF'
import sys, tomllib
with open(sys.argv[1], "rb") as f:
    for k, v in tomllib.load(f).items():  # the material.*strain_rate_* keys
        print(f"material.{k}={v!r}".replace("'", '"'))
EOF
)

# 2. The impact on mesh 1 and mesh 2, until settled or 40 and 60 ms.
mesh2=(--set packing.rmin=0.0026 --set packing.rmax=0.0079)
"$demix" run "$here/impact.toml" "${sets[@]}" --set "loading.duration=$duration" -o "$out/mesh1"
"$demix" run "$here/impact.toml" "${sets[@]}" "${mesh2[@]}" --set "loading.duration=$duration2" -o "$out/mesh2"
# Mesh 1 on two more packings (packing.seed): how much the result owes to one packing.
for seed in 2 3; do
  "$demix" run "$here/impact.toml" "${sets[@]}" --set packing.seed=$seed --set "loading.duration=$duration" \
    -o "$out/mesh1-seed-$seed"
done

# 3. The sensitivity runs, 5 ms each on mesh 1.
short=(--set loading.duration=5e-3)
"$demix" run "$here/impact.toml" "${sets[@]}" "${short[@]}" --set "material.strain_rate_slopes=[0.0, 0.0]" \
  --set "material.cohesion_strain_rate_slopes=[0.0, 0.0]" -o "$out/rate-off"
# T on CEB-FIP MC90's tension curve instead of Malvar & Ross's: one law for T and C0, as first fitted.
mc90=(--set material.strain_rate_break=30 --set "material.strain_rate_slopes=[0.03, 0.3333333333333333]"
      --set material.cohesion_strain_rate_break=30 --set "material.cohesion_strain_rate_slopes=[0.03, 0.3333333333333333]")
"$demix" run "$here/impact.toml" "${sets[@]}" "${short[@]}" "${mc90[@]}" -o "$out/rate-mc90"
# The contact friction at 30 deg, and at Phi_i's 15 deg, instead of YADE's 38.66.
for phi in 30 15; do
  "$demix" run "$here/impact.toml" "${sets[@]}" "${short[@]}" --set material.contact_friction_angle=$phi \
    --set fem.contact_friction_angle=$phi -o "$out/friction-$phi"
done
# Undamped contacts: fragments that rebound at the speed they met.
"$demix" run "$here/impact.toml" "${sets[@]}" "${short[@]}" --set material.contact_restitution=1 -o "$out/restitution-1"
# No rolling resistance: its cap at zero.
"$demix" run "$here/impact.toml" "${sets[@]}" "${short[@]}" --set material.rolling_friction=0 -o "$out/rolling-off"
# lambda_a is read from the pull-outs' bond files: copies with another value.
for lam in 1.5 3; do
  scenario="$out/impact-lambda-$lam.toml"
  "$python" - "$here/impact.toml" "$root/examples/11-pull-out" "$out" "$lam" "$scenario" <<'EOF'
import pathlib, re, sys
base, bonds, out, lam, scenario = sys.argv[1:]
text = pathlib.Path(base).read_text()
for bar in ("ha12", "ha8"):
    copy = pathlib.Path(out) / f"{bar}-bond-lambda-{lam}.toml"
    copy.write_text(re.sub(r"(?m)^interaction_factor = \S+", f"interaction_factor = {lam}",
                           (pathlib.Path(bonds) / f"{bar}-bond.toml").read_text()))
    text = text.replace(f'calibration = "../11-pull-out/{bar}-bond.toml"', f'calibration = "{copy}"')
pathlib.Path(scenario).write_text(text)
EOF
  "$demix" run "$scenario" "${sets[@]}" "${short[@]}" -o "$out/lambda-$lam"
done

# 4. Figures and the table.
for run in mesh1 mesh2; do figures "$run"; done
{
  echo "At 5 ms:"
  echo
  "$python" "$root/scripts/impact_table.py" --at 5e-3 "mesh 1=$out/mesh1" "mesh 2=$out/mesh2" \
    "strain-rate law off=$out/rate-off" "T on CEB-FIP MC90=$out/rate-mc90" "contact friction 30 deg=$out/friction-30" \
    "contact friction 15 deg=$out/friction-15" "contact restitution 1=$out/restitution-1" "rolling resistance off=$out/rolling-off" \
    "lambda_a 1.5=$out/lambda-1.5" "lambda_a 3=$out/lambda-3"
  echo
  echo "At the end:"
  echo
  "$python" "$root/scripts/impact_table.py" --at "$duration2" "mesh 1=$out/mesh1" "mesh 2=$out/mesh2"
} | tee "$out/table.md"
"$python" "$root/scripts/impact_scatter.py" --out "$out/scatter.png" "seed 1=$out/mesh1" \
  "seed 2=$out/mesh1-seed-2" "seed 3=$out/mesh1-seed-3" | tee "$out/scatter.md"
