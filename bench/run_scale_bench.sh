#!/bin/bash
# The scale-out run (a bench, not a test): the same small jobs (each
# --max-threads 1) on one roboemu-server with SQLite, on 1 replica and on 2
# replicas (each --threads 1) sharing one throwaway PostgreSQL on this
# machine (initdb + pg_ctl in a temp dir, as user postgres when run as
# root). Prints one markdown table: wall time, jobs/s and the speed-up per
# configuration, then the store's overhead against SQLite (PostgreSQL on 1
# replica minus SQLite, per job and per curve point). Builds nothing.
#
# Usage: bench/run_scale_bench.sh [BUILD_DIR] [--jobs N] [--cycles N]
#            [--report-every N] [--markdown FILE]
# Defaults: 40 jobs of 2000 cycles, a curve point every 10 cycles.
set -euo pipefail

# Flags as NAME VALUE pairs into the variables below; a leading BUILD_DIR.
build=build
jobs=40
cycles=2000
report_every=10
markdown=""
[[ $# -gt 0 && $1 != --* ]] && { build=$1; shift; }
while [[ $# -gt 0 ]]; do
  name=${1#--}
  case $name in
    jobs|cycles|markdown) printf -v "$name" '%s' "$2" ;;
    report-every) report_every=$2 ;;
    h|help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "run_scale_bench: unknown argument $1" >&2; exit 2 ;;
  esac
  shift 2
done

pg_bin=/usr/lib/postgresql/15/bin
server_bin=$build/server/roboemu-server
cli=$build/client/roboemu
[[ -x $server_bin && -x $cli ]] || {
  echo "run_scale_bench: build roboemu-server and roboemu first" \
       "(cmake --build $build --target roboemu-server roboemu)" >&2
  exit 2
}
[[ -x $pg_bin/initdb ]] || {
  echo "run_scale_bench: PostgreSQL 15 is not installed (scripts/setup.sh" \
       "installs postgresql)" >&2
  exit 2
}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/roboemu-scale.XXXXXX")
chmod 0755 "$tmp"
server_pids=()
pg_started=""
# initdb and postgres refuse to run as root.
as_pg() {
  if [[ $(id -u) == 0 ]]; then runuser -u postgres -- "$@"; else "$@"; fi
}
stop_servers() {
  for pid in "${server_pids[@]}"; do
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  server_pids=()
}
cleanup() {
  stop_servers
  if [[ -n $pg_started ]]; then
    as_pg "$pg_bin/pg_ctl" -D "$tmp/pg/data" stop -m immediate \
      >/dev/null 2>&1 || true
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# The PostgreSQL cluster: trust on loopback (a bench, on this machine only).
mkdir -p "$tmp/pg"
if [[ $(id -u) == 0 ]]; then chown postgres "$tmp/pg"; fi
as_pg "$pg_bin/initdb" -D "$tmp/pg/data" -U postgres --auth=trust \
  >"$tmp/pg/initdb.log" 2>&1
pg_port=$(free_port)
cat >>"$tmp/pg/data/postgresql.conf" <<EOF
listen_addresses = '127.0.0.1'
port = $pg_port
unix_socket_directories = '$tmp/pg'
max_connections = 100
EOF
as_pg "$pg_bin/pg_ctl" -D "$tmp/pg/data" -l "$tmp/pg/server.log" -w start \
  >/dev/null
pg_started=1
# Creates database $1 and prints its URL.
new_database() {
  as_pg "$pg_bin/psql" -h "$tmp/pg" -p "$pg_port" -U postgres -q \
    -c "CREATE DATABASE $1" >/dev/null
  echo "postgresql://postgres@127.0.0.1:$pg_port/$1"
}

# Starts one replica on store $1 with id $2 and appends its address to
# `addresses` (its output goes to a log: a pipe would keep callers waiting).
start_replica() {
  local db=$1 id=$2 port_file="$tmp/port.$2"
  "$server_bin" --listen=127.0.0.1:0 --port-file="$port_file" --db="$db" \
    --replica-id="$id" --threads=1 --max-running-jobs=1 \
    --max-queued-jobs=100000 --queue-poll-seconds=0.05 \
    >>"$tmp/server.$id.log" 2>&1 &
  server_pids+=($!)
  for _ in $(seq 300); do
    [[ -s $port_file ]] && break
    sleep 0.05
  done
  addresses+=("127.0.0.1:$(cat "$port_file")")
}

# Runs the jobs on the replicas at addresses "$@" (submitted round-robin)
# and prints the seconds from the first submission to the last finish.
run_jobs() {
  local addresses=("$@")
  local start end i=0
  start=$(date +%s.%N)
  for ((i = 0; i < jobs; i++)); do
    "$cli" train --server "${addresses[i % ${#addresses[@]}]}" --json \
      --preset en1v4 --hidden 10 --patterns 200 --test-patterns 100 \
      --max-cycles "$cycles" --report-every "$report_every" --seed $((i + 1)) \
      --max-threads 1 >/dev/null
  done
  while true; do
    local unfinished
    unfinished=$( { "$cli" jobs --server "${addresses[0]}" --state queued \
                      --limit 1000 --json;
                    "$cli" jobs --server "${addresses[0]}" --state running \
                      --limit 1000 --json; } |
      /usr/bin/python3 -c 'import json, sys
count = 0
for line in sys.stdin.read().split("\n"):
    line = line.strip()
    if line:
        value = json.loads(line)
        count += len(value.get("jobs", value) if isinstance(value, dict) else value)
print(count)')
    [[ $unfinished == 0 ]] && break
    sleep 0.05
  done
  end=$(date +%s.%N)
  /usr/bin/python3 -c 'import sys; print(float(sys.argv[2]) - float(sys.argv[1]))' \
    "$start" "$end"
}

declare -A seconds
run_config() {
  local name=$1 db=$2 replicas=$3
  addresses=()
  for ((r = 0; r < replicas; r++)); do
    start_replica "$db" "$name-$r"
  done
  seconds[$name]=$(run_jobs "${addresses[@]}")
  stop_servers
}

run_config sqlite "$tmp/bench.db" 1
run_config pg1 "$(new_database bench_1)" 1
run_config pg2 "$(new_database bench_2)" 2

points=$((jobs * ((cycles + report_every - 1) / report_every)))
report=$(/usr/bin/python3 - "$jobs" "$points" "${seconds[sqlite]}" \
           "${seconds[pg1]}" "${seconds[pg2]}" <<'EOF'
import sys
jobs, points = int(sys.argv[1]), int(sys.argv[2])
sqlite, pg1, pg2 = map(float, sys.argv[3:6])
print(f"{jobs} jobs, {points} curve points in all\n")
print("| configuration | wall s | jobs/s | speed-up vs 1 replica |")
print("|---|---:|---:|---:|")
for name, s in (("SQLite, 1 server", sqlite), ("PostgreSQL, 1 replica", pg1),
                ("PostgreSQL, 2 replicas", pg2)):
    print(f"| {name} | {s:.2f} | {jobs / s:.2f} | {pg1 / s:.2f}x |")
overhead = pg1 - sqlite
print(f"\nPostgreSQL's overhead against SQLite (1 replica): "
      f"{overhead * 1e3 / jobs:.2f} ms per job, "
      f"{overhead * 1e6 / points:.1f} us per curve point (wall-time "
      f"difference, spread over the jobs or the points).")
EOF
)
echo "$report"
if [[ -n $markdown ]]; then echo "$report" >"$markdown"; fi
