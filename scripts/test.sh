#!/usr/bin/env bash
# The test suite: set-up, build, every unit and regression test (ctest),
# then scripts/check.sh (sanitizers, fuzzing) unless --no-checks is given.
# Other arguments go to ctest, e.g. scripts/test.sh --no-checks -L unit.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
checks=1
args=()
for a in "$@"; do
  if [[ "$a" == --no-checks ]]; then checks=0; else args+=("$a"); fi
done
"$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure -j 2 "${args[@]}")
if ((checks)); then "$root/scripts/check.sh"; fi
