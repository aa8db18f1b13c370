#!/bin/bash
# The scale-out run (a bench, not a test): the same small jobs (each
# --max-threads 1) on one roboemu-server with SQLite, on 1 replica and on 2
# replicas (each --threads 1) sharing one throwaway PostgreSQL on this
# machine (initdb + pg_ctl in a temp dir, as user postgres when run as
# root). Prints one markdown table: wall time, jobs/s and the speed-up per
# configuration, then the store's overhead against SQLite (PostgreSQL on 1
# replica minus SQLite, per job and per curve point), then the watch
# latency across 2 replicas as a second table. The client is one process,
# bench/scale_bench.cc (built with the bench targets). Builds nothing.
#
# Usage: bench/run_scale_bench.sh [BUILD_DIR] [--jobs N] [--cycles N]
#            [--report-every N] [--watch-cycles N] [--watch-report-every N]
#            [--markdown FILE]
# Defaults: 40 jobs of 2000 cycles, a curve point every 10 cycles; the
# watched job 60000 cycles, a point every 5.
set -euo pipefail

# Flags as NAME VALUE pairs into the variables below; a leading BUILD_DIR.
build=build
jobs=40
cycles=2000
report_every=10
markdown=""
watch_cycles=60000
watch_report_every=5
[[ $# -gt 0 && $1 != --* ]] && { build=$1; shift; }
while [[ $# -gt 0 ]]; do
  name=${1#--}
  case $name in
    jobs|cycles|markdown) printf -v "$name" '%s' "$2" ;;
    report-every) report_every=$2 ;;
    watch-cycles) watch_cycles=$2 ;;
    watch-report-every) watch_report_every=$2 ;;
    h|help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "run_scale_bench: unknown argument $1" >&2; exit 2 ;;
  esac
  shift 2
done

pg_bin=/usr/lib/postgresql/15/bin
server_bin=$build/server/roboemu-server
client=$build/bench/roboemu_scale_bench
[[ -x $server_bin && -x $client ]] || {
  echo "run_scale_bench: build roboemu-server and roboemu_scale_bench first" \
       "(configure with -DROBOEMU_BUILD_BENCH=ON, then cmake --build $build" \
       "--target roboemu-server roboemu_scale_bench)" >&2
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

# Runs the jobs on the replicas at addresses "$@" (submitted round-robin by
# one client process) and prints the seconds from the first submission to
# the latest end_time the store records.
run_jobs() {
  local servers
  servers=$(IFS=,; echo "$*")
  "$client" run --servers "$servers" --jobs "$jobs" --cycles "$cycles" \
    --report-every "$report_every"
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

# Watch latency across replicas: one job trained on one of 2 replicas,
# watched from both.
addresses=()
db=$(new_database bench_3)
start_replica "$db" watch-0
start_replica "$db" watch-1
latency=$("$client" watch --train "${addresses[1]}" --other "${addresses[0]}" \
            --cycles "$watch_cycles" --report-every "$watch_report_every")
stop_servers

points=$((jobs * ((cycles + report_every - 1) / report_every)))
report=$(/usr/bin/python3 - "$jobs" "$points" "${seconds[sqlite]}" \
           "${seconds[pg1]}" "${seconds[pg2]}" "$latency" <<'EOF'
import json, sys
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
run = json.loads(sys.argv[6])
print(f"\nWatch latency, a point from the training replica to a watcher "
      f"on the other: {run['points']} points in {run['flushes']} "
      f"flushes\n")
print("| measure | p50 ms | p95 ms | p99 ms | max ms |")
print("|---|---:|---:|---:|---:|")
for name, key in (("arrival on the other replica minus arrival on the "
                   "trainer", "latency"),
                  ("age at arrival on the other replica (point made to "
                   "arrival)", "age_at_other")):
    m = run[key]
    print(f"| {name} | {m['p50_ms']:.1f} | {m['p95_ms']:.1f} | "
          f"{m['p99_ms']:.1f} | {m['max_ms']:.1f} |")
EOF
)
echo "$report"
if [[ -n $markdown ]]; then echo "$report" >"$markdown"; fi
