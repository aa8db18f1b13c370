# A roboemu-server of a script's own on a free loopback port, for the demo
# and the benchmark scripts. Source it (bash); it sets server_pid and
# address.
server_pid=""
address=""

# start_roboemu_server NAME BIN DIR [FLAG...]: starts BIN on 127.0.0.1:0 with
# the FLAGs, its output in DIR/server.log and its port in DIR/port, and
# returns once it listens. NAME prefixes the error, shown with the log, if
# the server exits or writes no port within 30 s.
start_roboemu_server() {
  local name=$1 bin=$2 dir=$3
  shift 3
  "$bin" --listen=127.0.0.1:0 --port-file="$dir/port" "$@" \
    >"$dir/server.log" 2>&1 &
  server_pid=$!
  for _ in $(seq 300); do
    [[ -s $dir/port ]] && break
    if ! kill -0 "$server_pid" 2>/dev/null; then
      echo "$name: roboemu-server exited:" >&2
      cat "$dir/server.log" >&2
      exit 1
    fi
    sleep 0.1
  done
  if [[ ! -s $dir/port ]]; then
    echo "$name: roboemu-server wrote no port file in 30 s" >&2
    exit 1
  fi
  address="127.0.0.1:$(tr -d '[:space:]' <"$dir/port")"
}

# stop_roboemu_server: SIGTERM and wait for it, if it still runs (for an
# EXIT trap). Returns 0 if it stopped then, 1 if it was not running.
stop_roboemu_server() {
  if [[ -n $server_pid ]] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
    server_pid=""
    return 0
  fi
  return 1
}
