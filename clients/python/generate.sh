#!/bin/sh
# Generates the Python stubs of proto/roboemu/v1 into OUTDIR/roboemu/v1.
#
# Usage: generate.sh OUTDIR
# Then put both clients/python and OUTDIR on PYTHONPATH (README.md).
# Environment: PROTOC (default protoc), GRPC_PYTHON_PLUGIN (default
# /usr/bin/grpc_python_plugin), PROTO_DIR (default: the repository's proto/).
# Debian's grpc_tools cannot compile proto3 `optional`, hence protoc and the
# plugin.
set -eu
if [ "$#" -ne 1 ]; then
  echo "usage: $0 OUTDIR" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
proto_dir=${PROTO_DIR:-$here/../../proto}
out=$1
if [ ! -f "$proto_dir/roboemu/v1/trainer.proto" ]; then
  echo "$0: no roboemu/v1/trainer.proto under $proto_dir (set PROTO_DIR)" >&2
  exit 1
fi
plugin=${GRPC_PYTHON_PLUGIN:-/usr/bin/grpc_python_plugin}
mkdir -p "$out/roboemu/v1"
"${PROTOC:-protoc}" \
  --python_out="$out" --grpc_python_out="$out" \
  --plugin=protoc-gen-grpc_python="$plugin" \
  -I "$proto_dir" "$proto_dir"/roboemu/v1/*.proto
# roboemu.v1 is a regular package; OUTDIR/roboemu deliberately has no
# __init__.py, so the source package's own __init__.py stays the one that runs.
: > "$out/roboemu/v1/__init__.py"
