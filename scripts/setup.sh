#!/usr/bin/env bash
# Installs the Debian 12 packages roboemu needs. Idempotent; runs apt-get as
# root, through sudo when not root. Used by the README, .ci/run and
# deploy/Dockerfile.
#   scripts/setup.sh           build, the main job and every test
#   scripts/setup.sh --bench   the same plus the benchmark peers (PyTorch on
#                              OpenBLAS, FANN: a few hundred MB)
#   scripts/setup.sh --build   build only (deploy/Dockerfile)
#   scripts/setup.sh --runtime only what the binaries need to run
set -euo pipefail

build_packages=(
  build-essential cmake ninja-build pkg-config git
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libeigen3-dev libabsl-dev libsqlite3-dev libpq-dev libcli11-dev
  libcpp-httplib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)
test_packages=(
  # The sanitizer and fuzz builds; scripts/format.sh --check.
  clang libclang-rt-14-dev clang-format
  python3 python3-grpcio python3-protobuf python3-numpy
  # tests/integration: security_test makes certificates, deploy_test reads
  # the compose file and Kubernetes manifests, dashboard_test drives the web
  # pages in headless Chromium.
  openssl python3-yaml chromium chromium-driver python3-selenium
  # The PostgreSQL store tests start a throwaway cluster (initdb, pg_ctl).
  postgresql
)
peer_packages=(python3-torch libfann-dev libopenblas0-pthread)
runtime_packages=(libgrpc++1.51 libprotobuf32 libsqlite3-0 libpq5
  libcpp-httplib0.11 ca-certificates)

case "${1:-}" in
  --runtime) packages=("${runtime_packages[@]}") ;;
  --build) packages=("${build_packages[@]}") ;;
  --bench) packages=("${build_packages[@]}" "${test_packages[@]}" "${peer_packages[@]}") ;;
  "") packages=("${build_packages[@]}" "${test_packages[@]}") ;;
  *) echo "usage: $0 [--bench|--build|--runtime]" >&2; exit 2 ;;
esac

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
