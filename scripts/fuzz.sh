#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang, ASan and UBSan (in
# build-asan/, shared with scripts/test.sh --sanitize) and runs each for a
# bounded time on a temporary copy of its committed corpus,
# tests/fuzz/corpus/<target>/ (never written here: new inputs stay in the
# copy). Fails on any crash, leak, timeout or
# out-of-memory, printing the reproducer's path and its replay.
#   scripts/fuzz.sh [--seconds N] [--targets "start_job query emulator_text csv"]
# N defaults to 60 per target. Replay one input: build-asan/tests/fuzz/fuzz_<target> FILE
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
targets=(start_job query emulator_text csv)
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --targets) read -r -a targets <<< "$2"; shift 2 ;;
    *) echo "usage: $0 [--seconds N] [--targets \"NAME ...\"]" >&2; exit 2 ;;
  esac
done
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz: --seconds must be a positive integer, got \"$seconds\"" >&2
  exit 2
fi

# The sanitized build of scripts/test.sh --sanitize: after that, only the
# fuzz binaries are left to link.
source scripts/sanitize_flags.sh
dir=build-asan
cmake -S . -B "$dir" -G Ninja "${sanitize_flags[@]}" >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build "$dir" -j "$(nproc)" --target "${build_targets[@]}"

work="$(mktemp -d "${TMPDIR:-/tmp}/roboemu-fuzz.XXXXXX")"
trap 'rm -rf "$work"' EXIT
# Reproducers outlive the run, beside the build.
artifacts="$PWD/$dir/fuzz-artifacts"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
for t in "${targets[@]}"; do
  binary="$dir/tests/fuzz/fuzz_$t"
  corpus="$work/$t"
  mkdir -p "$corpus" "$artifacts/$t"
  cp tests/fuzz/corpus/"$t"/* "$corpus"/
  echo "fuzz: $t for ${seconds}s on $(ls "$corpus" | wc -l) seeds"
  # stderr of the code under test (one log line per failed request) is
  # closed: libFuzzer and the sanitizers still report on their own stream.
  rc=0
  "$binary" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
    -close_fd_mask=2 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$t/" "$corpus" >"$work/$t.log" 2>&1 || rc=$?
  grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb)' \
    "$work/$t.log" | sed "s/^/fuzz: $t: /" || true
  found="$(find "$artifacts/$t" -type f -newer "$corpus" | head -n 1)"
  if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
    failed+=("$t")
    echo "fuzz: $t FAILED (exit $rc); libFuzzer's log ends:" >&2
    tail -n 60 "$work/$t.log" >&2
    if [ -n "$found" ]; then
      echo "fuzz: reproducer: $found" >&2
      echo "fuzz: its replay with the target's own output:" >&2
      "$binary" "$found" 2>&1 | tail -n 40 >&2 || true
    fi
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (reproducers under $artifacts)" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets x ${seconds}s: no crash, leak or timeout"
