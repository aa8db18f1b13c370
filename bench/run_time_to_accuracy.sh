#!/bin/bash
# Time to accuracy (a bench, not a test): starts roboemu-server on a free
# loopback port with a temporary store and the whole pool, trains each best
# recipe in turn for --seconds with a fresh seed and a 5,000-pattern test set
# scored every --report-every cycles, and prints the markdown table of
# bench/time_to_accuracy.py (seconds to the seed's Table 4.1 figure and to
# the previous best, test rms_pct by 60, 180 and 600 s). With --encoding,
# each preset trains with that encoding (a `train --encoding` name) instead
# of its own. Builds nothing.
#
# Usage: bench/run_time_to_accuracy.sh [BUILD_DIR] [--seconds N]
#            [--presets best_en1,...] [--encoding NAME] [--seed N]
#            [--threads N] [--markdown FILE]
set -euo pipefail

build=build
if [[ $# -gt 0 && $1 != --* ]]; then
  build=$1
  shift
fi
seconds=600
presets=best_en1,best_en2,best_en3,best_en4,best_dyn1
seed=20261217
threads=2
markdown=""
encoding=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --presets) presets=$2; shift 2 ;;
    --encoding) encoding=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --markdown) markdown=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "run_time_to_accuracy: unknown argument $1" >&2; exit 2 ;;
  esac
done

server_bin=$build/server/roboemu-server
cli=$build/client/roboemu
for binary in "$server_bin" "$cli"; do
  if [[ ! -x $binary ]]; then
    echo "run_time_to_accuracy: $binary not built (cmake --build $build" \
         "--target roboemu-server roboemu)" >&2
    exit 2
  fi
done

source "$(dirname "$0")/../scripts/lib/server.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/roboemu-tta.XXXXXX")
cleanup() {
  stop_roboemu_server || true
  rm -rf "$tmp"
}
trap cleanup EXIT

start_roboemu_server run_time_to_accuracy "$server_bin" "$tmp" \
  --db="$tmp/tta.db" --threads="$threads" --max-running-jobs=1

runs=()
encoding_flags=()
label_suffix=""
if [[ -n $encoding ]]; then
  encoding_flags=(--encoding "$encoding")
  label_suffix="@$encoding"
fi
IFS=, read -ra preset_list <<<"$presets"
for preset in "${preset_list[@]}"; do
  echo "run_time_to_accuracy: $preset$label_suffix for ${seconds} s" >&2
  # No target: the run goes on for the whole budget.
  "$cli" train --server "$address" --preset "$preset" "${encoding_flags[@]}" \
    --seed "$seed" --test-patterns 5000 --max-seconds "$seconds" \
    --max-cycles 1000000 --target-rms 0 --watch --json >"$tmp/$preset.jsonl"
  runs+=("$preset$label_suffix=$tmp/$preset.jsonl")
done

table=$(/usr/bin/python3 "$(dirname "$0")/time_to_accuracy.py" "${runs[@]}")
echo "$table"
if [[ -n $markdown ]]; then
  {
    echo "Time to accuracy: each best recipe alone on $threads threads for" \
         "$seconds s, seed $seed, 5,000 fresh test patterns."
    echo
    echo "$table"
  } >"$markdown"
fi
