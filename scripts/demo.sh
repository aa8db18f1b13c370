#!/usr/bin/env bash
# The roboemu demo: builds the two binaries (Release, in build/) if needed,
# starts roboemu-server on a free loopback port with a store in a temporary
# directory, trains an emulator while watching its error curve live, then
# compares the trained network's readings (`roboemu query`) with the exact
# analytical ones (`roboemu simulate`) at a few poses and draws both in an SVG. The server is
# stopped with SIGTERM on exit, whatever happens.
#
#   scripts/demo.sh [--preset NAME] [--seconds N] [--db PATH]
#                   [--build-dir DIR] [--out DIR]
#
# Defaults: --preset best_en1 (Adam on a wide en1 network), --seconds 40,
# a temporary store, build/ and ./roboemu-demo for the SVGs.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build"
preset=best_en1
seconds=40
db=""
out="$PWD/roboemu-demo"

usage() {
  sed -n '9,10p' "$0" | sed 's/^#  */usage: /' >&2
  exit 2
}
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset="${2:?}"; shift 2 ;;
    --seconds) seconds="${2:?}"; shift 2 ;;
    --db) db="${2:?}"; shift 2 ;;
    --build-dir) build="${2:?}"; shift 2 ;;
    --out) out="${2:?}"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "demo.sh: unknown argument $1" >&2; usage ;;
  esac
done

step() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

# --- build ------------------------------------------------------------------
step "Building roboemu and roboemu-server (Release) in $build"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
# Incremental: a no-op when the binaries are up to date.
cmake --build "$build" --target roboemu roboemu-server
cli="$build/client/roboemu"
server_bin="$build/server/roboemu-server"

# --- server -----------------------------------------------------------------
source "$root/scripts/lib/server.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/roboemu-demo.XXXXXX")
cleanup() {
  if stop_roboemu_server; then echo "server stopped"; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

[ -n "$db" ] || db="$tmp/store.db"
step "Starting roboemu-server (store: $db)"
start_roboemu_server demo "$server_bin" "$tmp" --db="$db"
s=(--server "$address")
echo "listening on $address"

# --- train ------------------------------------------------------------------
step "Training preset $preset for at most $seconds s (live)"
"$cli" train --preset "$preset" --max-seconds "$seconds" --watch "${s[@]}"

# The newest job and its model are ours.
job_json=$("$cli" jobs --limit 1 --json "${s[@]}")
job=$(grep -o '"id":"[^"]*"' <<<"$job_json" | head -1 | cut -d'"' -f4)
model=$(grep -o '"model_id":"[^"]*"' <<<"$job_json" | head -1 | cut -d'"' -f4)
[ -n "$model" ] || { echo "the job published no model" >&2; exit 1; }

step "The model"
"$cli" model "$model" "${s[@]}" | sed -n '1,13p'

# --- compare ----------------------------------------------------------------
model_json=$("$cli" model "$model" --json "${s[@]}")
env=$(grep -o '"environment":"[^"]*"' <<<"$model_json" | head -1 |
      cut -d'"' -f4)
inputs=$(grep -o '"input_names":\[[^]]*\]' <<<"$model_json" |
         sed 's/.*\[//; s/\]//; s/"//g')
if [ "$inputs" != "x,y,theta" ]; then
  echo "(the comparison below is for emulators without obstacles; $preset" \
       "takes $inputs)"
else
  poses=("1.5,2,0.3" "3,1.2,-0.4" "2.5,3.5,1.57")
  {
    echo "x,y,theta"
    printf '%s\n' "${poses[@]}"
  } >"$tmp/poses.csv"
  step "Readings at ${#poses[@]} poses: exact (roboemu simulate) vs trained network (roboemu query)"
  "$cli" simulate sensors --env "$env" -i "$tmp/poses.csv" >"$tmp/sim.csv"
  "$cli" query "$model" -i "$tmp/poses.csv" "${s[@]}" >"$tmp/model.csv"
  # One line per sensor, a column pair per pose.
  awk -F, -v poses="${poses[*]}" '
    FNR == 1 { next }
    FILENAME == ARGV[1] { for (i = 1; i <= NF; ++i) sim[FNR - 1, i] = $i; n = NF; rows = FNR - 1; next }
    { for (i = 1; i <= NF; ++i) mod[FNR - 1, i] = $i }
    END {
      split(poses, p, " ")
      printf "%-6s", "sensor"
      for (r = 1; r <= rows; ++r) printf " | %-25s", "pose " p[r]
      printf "\n%-6s", ""
      for (r = 1; r <= rows; ++r) printf " | %7s %7s %8s", "exact", "network", "error"
      printf "\n"
      for (i = 1; i <= n; ++i) {
        printf "r%-5d", i - 1
        for (r = 1; r <= rows; ++r) {
          e = sim[r, i]; m = mod[r, i]
          printf " | %7.3f %7.3f %+8.3f", e, m, m - e
          sq[r] += (m - e) ^ 2
        }
        printf "\n"
      }
      printf "%-6s", "rms"
      for (r = 1; r <= rows; ++r) printf " | %7s %7s %8.3f", "", "", sqrt(sq[r] / n)
      printf "\n"
    }' "$tmp/sim.csv" "$tmp/model.csv"

  mkdir -p "$out"
  step "Drawing $out/scene.svg and $out/curves.svg"
  "$cli" render --model "$model" --pose "${poses[0]}" -o "$out/scene.svg" \
    "${s[@]}"
  echo "scene.svg: the network's readings solid blue, the exact (analytical)" \
       "ones dashed red with a dot at each (hover a beam for its numbers)"
fi
mkdir -p "$out"
"$cli" plot "$job" -o "$out/curves.svg" "${s[@]}"
echo "curves.svg: the job's train and test rms_pct per cycle, log scale"

step "Done"
echo "With a server of your own (roboemu-server --db=store.db), try:"
echo "  $cli train --preset best_en1 --max-seconds 60 --watch"
echo "  $cli query MODEL --pose 1.5,2,0.3"
