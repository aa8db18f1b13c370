# syntax=docker/dockerfile:1
# roboemu: build on Debian 12 with the project's own package list, run the
# two binaries in a slim Debian 12 image as an unprivileged user.
#   docker build -f deploy/Dockerfile -t roboemu .      (from the repo root)
# See deploy/README.md for TLS files, the token secret and the volume.

FROM debian:bookworm AS build
# The package list first, so source edits don't invalidate this layer.
COPY scripts/setup.sh /src/scripts/setup.sh
RUN /src/scripts/setup.sh --build && rm -rf /var/lib/apt/lists/*
COPY . /src
# No -march=native: the image must run on any x86-64, not just the builder.
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DROBOEMU_NATIVE=OFF -DROBOEMU_BUILD_BENCH=OFF \
    && cmake --build /build --target roboemu-server roboemu

FROM debian:bookworm-slim AS runtime
COPY scripts/setup.sh /tmp/setup.sh
RUN /tmp/setup.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/setup.sh
# A fixed uid/gid, so volume ownership and Kubernetes' runAsUser agree.
RUN groupadd --system --gid 10001 roboemu \
    && useradd --system --uid 10001 --gid roboemu --no-create-home \
         --home-dir /var/lib/roboemu --shell /usr/sbin/nologin roboemu \
    && install -d -o roboemu -g roboemu -m 0750 /var/lib/roboemu
COPY --from=build /build/server/roboemu-server /usr/local/bin/roboemu-server
COPY --from=build /build/client/roboemu /usr/local/bin/roboemu
USER 10001:10001
# The SQLite job and model store (and its -wal/-shm files) live here.
VOLUME ["/var/lib/roboemu"]
EXPOSE 50051
STOPSIGNAL SIGTERM
# The probe is `roboemu health` (grpc.health.v1.Health/Check, exit 0 when
# SERVING). The health service needs no token, but the port speaks TLS, so
# the probe trusts the mounted CA and expects the certificate to name
# localhost (see README).
HEALTHCHECK --interval=30s --timeout=5s --start-period=15s --retries=3 \
  CMD ["/usr/local/bin/roboemu", "health", "--server=127.0.0.1:50051", \
       "--tls-ca=/etc/roboemu/tls/ca.crt", "--tls-server-name=localhost", \
       "--timeout=4"]
ENTRYPOINT ["/usr/local/bin/roboemu-server"]
# 0.0.0.0 is not loopback, so the server insists on TLS and a token:
# mount the certificate and key at /etc/roboemu/tls and the token as the
# secret /run/secrets/roboemu_token. shutdown_seconds stays below Docker's
# default 10 s stop timeout.
CMD ["--listen=0.0.0.0:50051", "--db=/var/lib/roboemu/roboemu.db", \
     "--tls-cert=/etc/roboemu/tls/tls.crt", \
     "--tls-key=/etc/roboemu/tls/tls.key", \
     "--token-file=/run/secrets/roboemu_token", \
     "--shutdown-seconds=8"]
