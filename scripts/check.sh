#!/usr/bin/env bash
# Checks beyond the test suite (docs/reliability.md):
#  1. a clang build with AddressSanitizer and UndefinedBehaviorSanitizer in
#     build-check/, and the unit tests run there;
#  2. every libFuzzer target (fuzz/) for DEMIX_FUZZ_SECONDS (default 20) over
#     a scratch copy of its seed corpus (fuzz/corpus/<reader>/, never written).
# A crashing input is kept under build-check/fuzz-crashes/<reader>/.
#   scripts/check.sh              # both
#   DEMIX_FUZZ_SECONDS=3600 scripts/check.sh   # a longer fuzzing campaign
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
export CCACHE_DIR="${CCACHE_DIR:-$root/.ccache}"
build="$root/build-check"
# One process (no MPI): the tests here never start mpirun, and Open MPI's
# libraries are not instrumented either.
# Gmsh and its libraries (FreeImage, VTK) are not instrumented: their own
# allocations and frees at exit are not ours to report. Set before the build,
# which runs the test programs to list their tests.
export ASAN_OPTIONS="detect_leaks=0:alloc_dealloc_mismatch=0:detect_odr_violation=0:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEMIX_BUILD_PYTHON=OFF \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DDEMIX_SANITIZE=ON -DDEMIX_BUILD_FUZZERS=ON -DDEMIX_BUILD_BENCHMARKS=OFF -DDEMIX_USE_MPI=OFF >/dev/null
cmake --build "$build" -j 2

# All but one: Solid.BarUnderTensionYields takes 12 s natively and 6 min
# here; the fibre-beam updates it runs are in the other FE tests too.
echo "check: unit tests under ASan + UBSan"
(cd "$build" && ctest -L unit -E '^Solid\.BarUnderTensionYields$' --output-on-failure -j 2)

seconds="${DEMIX_FUZZ_SECONDS:-20}"
for reader in scenario calibration assembly msh; do
  scratch="$(mktemp -d)"
  crashes="$build/fuzz-crashes/$reader"
  mkdir -p "$crashes"
  echo "check: fuzz_$reader for $seconds s"
  if ! "$build/fuzz/fuzz_$reader" "$scratch" "$root/fuzz/corpus/$reader" -max_total_time="$seconds" \
       -max_len=65536 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$crashes/" -print_final_stats=1 \
       > "$build/fuzz-$reader.log" 2>&1; then
    tail -40 "$build/fuzz-$reader.log"
    echo "check: fuzz_$reader failed; the input is in $crashes/" >&2
    rm -rf "$scratch"
    exit 1
  fi
  grep -E "stat::number_of_executed_units|cov:" "$build/fuzz-$reader.log" | tail -2
  rm -rf "$scratch"
done
echo "check: all passed"
