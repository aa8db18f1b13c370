# docker compose -f deploy/compose.scale.yaml up -d   (from the repo root)
# PostgreSQL and three roboemu-server replicas sharing it: any replica
# answers any call, and each claims jobs from the queue in the database.
# Needs deploy/tls/{tls.crt,tls.key,ca.crt}, deploy/secrets/roboemu_token
# and deploy/secrets/postgres_password (deploy/README.md shows how).
name: roboemu-scale
x-replica: &replica
  image: roboemu:latest
  user: "10001:10001"
  read_only: true
  cap_drop: [ALL]
  security_opt:
    - no-new-privileges:true
  stop_grace_period: 30s
  restart: unless-stopped
  depends_on:
    postgres:
      condition: service_healthy
  volumes:
    - ./tls:/etc/roboemu/tls:ro
  secrets:
    - roboemu_token
  healthcheck:
    test: ["CMD", "/usr/local/bin/roboemu", "health",
           "--server=127.0.0.1:50051", "--tls-ca=/etc/roboemu/tls/ca.crt",
           "--tls-server-name=localhost", "--timeout=4"]
    interval: 30s
    timeout: 5s
    start_period: 15s
    retries: 3
services:
  postgres:
    image: postgres:15-bookworm
    environment:
      POSTGRES_USER: roboemu
      POSTGRES_DB: roboemu
      POSTGRES_PASSWORD_FILE: /run/secrets/postgres_password
    secrets:
      - postgres_password
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "roboemu", "-d", "roboemu"]
      interval: 5s
      timeout: 5s
      retries: 10
    restart: unless-stopped
  roboemu-1:
    <<: *replica
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    # The password comes from the environment the shell gives compose
    # (ROBOEMU_DB_PASSWORD, the content of deploy/secrets/postgres_password).
    # Each replica names itself replica-<random hex> (--replica-id).
    command: &command
      - --listen=0.0.0.0:50051
      - --db=postgresql://roboemu:${ROBOEMU_DB_PASSWORD}@postgres:5432/roboemu
      - --tls-cert=/etc/roboemu/tls/tls.crt
      - --tls-key=/etc/roboemu/tls/tls.key
      - --token-file=/run/secrets/roboemu_token
      - --max-running-jobs=2
      - --max-queued-jobs=256
      - --lease-seconds=15
      - --heartbeat-seconds=3
      - --shutdown-seconds=20
    ports:
      - "50051:50051"
  roboemu-2:
    <<: *replica
    command: *command
    ports:
      - "50052:50051"
  roboemu-3:
    <<: *replica
    command: *command
    ports:
      - "50053:50051"
secrets:
  roboemu_token:
    file: ./secrets/roboemu_token
  postgres_password:
    file: ./secrets/postgres_password
volumes:
  postgres-data: {}
