#!/usr/bin/env bash
# Builds roboemu and runs every test.
#   scripts/test.sh              Release build in build/
#   scripts/test.sh --sanitize   ASan + UBSan build in build-asan/ (clang, with
#                                the libFuzzer targets that scripts/fuzz.sh runs)
#   scripts/test.sh --tsan       ThreadSanitizer build in build-tsan/ (clang)
# Extra arguments after the mode go to ctest (e.g. -R core_).
set -euo pipefail
cd "$(dirname "$0")/.."

# Shared with scripts/fuzz.sh, which builds in the same directory.
source scripts/sanitize_flags.sh

mode="${1:-}"
case "$mode" in
  # One build serves the sanitized tests and the fuzzers: ROBOEMU_FUZZ is
  # ASan + UBSan plus libFuzzer's coverage instrumentation.
  --sanitize) shift; dir=build-asan; flags=("${sanitize_flags[@]}") ;;
  --tsan) shift; dir=build-tsan; flags=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O2 -DROBOEMU_TSAN=ON -DROBOEMU_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER=clang++) ;;
  *) dir=build; flags=() ;;
esac

jobs="$(nproc)"
cmake -S . -B "$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$jobs"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir "$dir" --output-on-failure -j "$jobs" "$@"
