# docker compose -f deploy/compose.yaml up -d   (from the repo root)
# Needs deploy/tls/{tls.crt,tls.key,ca.crt} and deploy/secrets/roboemu_token
# (deploy/README.md shows how to make them).
name: roboemu
services:
  roboemu:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: roboemu:latest
    # The image's CMD, spelled out: TLS and the bearer token on 0.0.0.0.
    command:
      - --listen=0.0.0.0:50051
      - --db=/var/lib/roboemu/roboemu.db
      - --tls-cert=/etc/roboemu/tls/tls.crt
      - --tls-key=/etc/roboemu/tls/tls.key
      - --token-file=/run/secrets/roboemu_token
      - --max-running-jobs=2
      - --max-queued-jobs=64
      - --shutdown-seconds=20
    ports:
      - "50051:50051"
    volumes:
      - roboemu-data:/var/lib/roboemu
      - ./tls:/etc/roboemu/tls:ro
    secrets:
      - roboemu_token
    user: "10001:10001"
    read_only: true
    cap_drop: [ALL]
    security_opt:
      - no-new-privileges:true
    # Longer than --shutdown-seconds, so running jobs are stored INTERRUPTED
    # (resumable, checkpointed if due) and queued ones stay queued.
    stop_grace_period: 30s
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "/usr/local/bin/roboemu", "health",
             "--server=127.0.0.1:50051", "--tls-ca=/etc/roboemu/tls/ca.crt",
             "--tls-server-name=localhost", "--timeout=4"]
      interval: 30s
      timeout: 5s
      start_period: 15s
      retries: 3
secrets:
  roboemu_token:
    file: ./secrets/roboemu_token
volumes:
  roboemu-data: {}
