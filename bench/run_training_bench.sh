#!/bin/sh
# Runs ours, the PyTorch peer and the FANN peer; prints one table.
# Usage: bench/run_training_bench.sh BUILD_DIR [--markdown FILE] [options]
# Builds nothing; see bench/README.md. Uses Debian's Python, which has torch.
set -eu
exec /usr/bin/python3 "$(dirname "$0")/run_training_bench.py" "$@"
