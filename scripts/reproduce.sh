#!/usr/bin/env bash
# Regenerates the report under docs/results/ (linked from the README): the
# seed's Figure 4.1 and Table 4.1 through an embedded roboemu-server, then the
# best recipes best_en1 ... best_dyn1 against their accuracy bars, then the
# controllers of docs/model.md §10 (controllers.md: through the best emulators,
# through en1v10's, through the analytical models, and the rule baseline, on
# 1,000 fresh scenes). Builds the two binaries (Release, in build/) if needed.
# About 20 minutes on 2 cores, and about 20 more for the controllers.
#
#   scripts/reproduce.sh [--out DIR] [extra `roboemu reproduce` flags]
#
# e.g. scripts/reproduce.sh --out /tmp/r --quick   (about a minute)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build"
out="$root/docs/results"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?}"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" --target roboemu roboemu-server
"$build/client/roboemu" reproduce --best --out "$out" \
  --server-binary "$build/server/roboemu-server" "${args[@]}"
"$build/client/roboemu" reproduce --controllers --out "$out" \
  --server-binary "$build/server/roboemu-server" "${args[@]}"
