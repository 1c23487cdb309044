#!/usr/bin/env bash
# The validation suite: set-up, build, then every validation case rerun and
# checked against its reference (scripts/validation/validate.py; its
# options: --quick, --case SLUG, -o DIR, --publish, --list). Writes
# results/validation/ and its report; exits 1 if a figure fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh"
exec "${DEMIX_PYTHON:-/usr/bin/python3}" "$root/scripts/validation/validate.py" "$@"
