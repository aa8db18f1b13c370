#!/bin/bash
# The load run (a bench, not a test): starts roboemu-server on
# a free loopback port with a temporary store, trains a small model to
# query, starts two long training jobs to watch, runs several
# roboemu_load_bench client processes at once for --seconds, and prints one
# markdown table (per RPC kind: calls, calls/s, p50, p99, errors). Exits
# non-zero if any call failed. Builds nothing; see bench/README.md.
# With --idle the two jobs are stopped before the load starts: the same
# calls (the watches read the stopped jobs' curves) on an idle server, the
# baseline for what training costs the callers.
#
# Usage: bench/run_load_bench.sh [BUILD_DIR] [--seconds N] [--clients N]
#            [--threads N] [--idle] [--markdown FILE]
# Environment: LOAD_SECONDS, LOAD_CLIENTS override the defaults (30, 4).
set -euo pipefail

build=build
if [[ $# -gt 0 && $1 != --* ]]; then
  build=$1
  shift
fi
seconds=${LOAD_SECONDS:-30}
clients=${LOAD_CLIENTS:-4}
client_threads=2
markdown=""
idle=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --clients) clients=$2; shift 2 ;;
    --threads) client_threads=$2; shift 2 ;;
    --idle) idle=1; shift ;;
    --markdown) markdown=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "run_load_bench: unknown argument $1" >&2; exit 2 ;;
  esac
done

server_bin=$build/server/roboemu-server
cli=$build/client/roboemu
bench=$build/bench/roboemu_load_bench
for binary in "$server_bin" "$cli" "$bench"; do
  if [[ ! -x $binary ]]; then
    echo "run_load_bench: $binary not built (cmake --build $build" \
         "--target roboemu-server roboemu roboemu_load_bench)" >&2
    exit 2
  fi
done

source "$(dirname "$0")/../scripts/lib/server.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/roboemu-load.XXXXXX")
bench_pids=()
cleanup() {
  for pid in "${bench_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  stop_roboemu_server || true
  rm -rf "$tmp"
}
trap cleanup EXIT

# One value of a --json line: field NAME of the object on stdin.
json_field() {
  /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin).get(sys.argv[1], ""))' "$1"
}

start_roboemu_server run_load_bench "$server_bin" "$tmp" --db="$tmp/load.db" \
  --max-running-jobs=2
remote=(--server "$address" --timeout 60)

# The model to query: a small en1 emulator (3 inputs, 34 outputs).
model=$("$cli" train --preset en1v4 --hidden 20 --max-cycles 200 --wait --json \
          "${remote[@]}" | json_field model_id)
[[ -n $model ]] || { echo "run_load_bench: no model trained" >&2; exit 1; }

# Two jobs that train through the whole run (about 10^4 cycles/s at most;
# one report per 100 cycles stays under the server's curve-point limit).
jobs=()
for seed in 1 2; do
  jobs+=("$("$cli" train --preset en1v10 --seed "$seed" --max-cycles 5000000 \
             --report-every 100 "${remote[@]}")")
done
# Each watch reads 5 curve points from the start: wait until they exist.
for job in "${jobs[@]}"; do
  for _ in $(seq 300); do
    cycles=$("$cli" job "$job" --json "${remote[@]}" | json_field cycles)
    [[ ${cycles:-0} -ge 500 ]] && break
    sleep 0.1
  done
  [[ ${cycles:-0} -ge 500 ]] || { echo "run_load_bench: job $job not training" >&2; exit 1; }
done
watch=$(IFS=,; echo "${jobs[*]}")
training="while two en1v10 jobs train"
if [[ $idle -eq 1 ]]; then
  for job in "${jobs[@]}"; do
    "$cli" stop "$job" "${remote[@]}" >/dev/null
    for _ in $(seq 300); do
      state=$("$cli" job "$job" --json "${remote[@]}" | json_field state)
      [[ $state == JOB_STATE_STOPPED ]] && break
      sleep 0.1
    done
    [[ $state == JOB_STATE_STOPPED ]] || { echo "run_load_bench: job $job not stopped" >&2; exit 1; }
  done
  training="on an idle server (the two jobs stopped)"
fi

echo "load: $clients clients x $client_threads threads for ${seconds} s against" \
     "$address (model $model, watching $watch)" >&2
for i in $(seq "$clients"); do
  "$bench" --server "$address" --model "$model" --watch "$watch" \
    --seconds "$seconds" --threads "$client_threads" --seed "$i" \
    >"$tmp/bench.$i.json" 2>"$tmp/bench.$i.err" &
  bench_pids+=($!)
done
failed=0
for i in "${!bench_pids[@]}"; do
  if ! wait "${bench_pids[$i]}"; then
    echo "run_load_bench: client $((i + 1)) failed:" >&2
    cat "$tmp/bench.$((i + 1)).err" >&2
    failed=1
  fi
done
bench_pids=()
[[ $failed -eq 0 ]] || exit 1

# The server's view at the end of the load, for the record.
"$cli" status "${remote[@]}" >"$tmp/status.txt"
if [[ $idle -eq 0 ]]; then
  for job in "${jobs[@]}"; do "$cli" stop "$job" "${remote[@]}" >/dev/null; done
fi

status=0
/usr/bin/python3 - "$tmp" "$clients" "$client_threads" "$seconds" "$markdown" \
  "$training" <<'EOF' || status=$?
import glob, json, math, sys

tmp, clients, threads, seconds, markdown, training = sys.argv[1:7]
lines = []
for path in sorted(glob.glob(tmp + "/bench.*.json")):
    with open(path) as f:
        text = f.read().strip()
    if not text:
        sys.exit(f"run_load_bench: {path}: no report")
    lines.append(json.loads(text.splitlines()[-1]))
if len(lines) != int(clients):
    sys.exit(f"run_load_bench: {len(lines)} reports for {clients} clients")

def percentile(histogram, growth, q):
    # The same rank as load_bench: element min(n - 1, floor(q n)) in order;
    # a bucket [g^b, g^(b+1)) us stands for its geometric middle.
    n = sum(histogram.values())
    if n == 0:
        return 0.0
    rank = min(n - 1, int(q * n))
    seen = 0
    for bucket in sorted(histogram):
        seen += histogram[bucket]
        if seen > rank:
            return growth ** (bucket + 0.5)
    return 0.0

growth = lines[0]["histogram_growth"]
wall = max(line["seconds"] for line in lines)
rows = []
total_calls = total_errors = 0
for kind in lines[0]["kinds"]:
    calls = sum(line["kinds"][kind]["calls"] for line in lines)
    errors = sum(line["kinds"][kind]["errors"] for line in lines)
    histogram = {}
    for line in lines:
        for bucket, count in line["kinds"][kind]["histogram"].items():
            histogram[int(bucket)] = histogram.get(int(bucket), 0) + count
    # The clients run side by side: their rates add up.
    rate = sum(line["kinds"][kind]["calls_per_second"] for line in lines)
    rows.append((kind, calls, rate, percentile(histogram, growth, 0.50),
                 percentile(histogram, growth, 0.99), errors))
    total_calls += calls
    total_errors += errors

out = [f"{clients} client processes x {threads} threads, {wall:.1f} s, "
       f"{training}", "",
       "| RPC | calls | calls/s | p50 (ms) | p99 (ms) | errors |",
       "|---|---:|---:|---:|---:|---:|"]
for kind, calls, rate, p50, p99, errors in rows:
    out.append(f"| {kind} | {calls} | {rate:.0f} | {p50 / 1000:.2f} | "
               f"{p99 / 1000:.2f} | {errors} |")
out.append(f"| all | {total_calls} | {total_calls / wall:.0f} | | | "
           f"{total_errors} |")
with open(tmp + "/status.txt") as f:
    out += ["", "Server status at the end of the load:", "", "```",
            f.read().rstrip(), "```"]
samples = [s for line in lines for s in line["error_samples"]]
if samples:
    out += ["", "First errors:"] + [f"- {s}" for s in samples[:5]]
text = "\n".join(out) + "\n"
sys.stdout.write(text)
if markdown:
    with open(markdown, "w") as f:
        f.write(text)
if total_errors != 0:
    sys.exit(f"run_load_bench: {total_errors} calls failed")
EOF

kill -TERM "$server_pid"
if ! wait "$server_pid"; then
  echo "run_load_bench: the server did not stop cleanly:" >&2
  tail -5 "$tmp/server.log" >&2
  status=1
fi
server_pid=""
exit "$status"
