#!/usr/bin/env bash
# Applies clang-format (the root .clang-format) to every C++ source git
# tracks; with --check, changes nothing and lists the files that differ
# (exit 1 if any), as CI runs it.
#   scripts/format.sh [--check]
set -euo pipefail
cd "$(dirname "$0")/.."

clang_format=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$clang_format" ]; then
  echo "format: clang-format not found (scripts/setup.sh installs it)" >&2
  exit 2
fi
mapfile -t sources < <(git ls-files -- '*.h' '*.cc' ':!:tests/fuzz/corpus/*')

case "${1:-}" in
  --check)
    differ=()
    for f in "${sources[@]}"; do
      if ! "$clang_format" --style=file "$f" | cmp -s - "$f"; then differ+=("$f"); fi
    done
    if [ ${#differ[@]} -gt 0 ]; then
      printf 'format: %s is not clang-formatted\n' "${differ[@]}" >&2
      echo "format: run scripts/format.sh" >&2
      exit 1
    fi
    echo "format: ${#sources[@]} files clang-formatted"
    ;;
  "") "$clang_format" --style=file -i "${sources[@]}" ;;
  *) echo "usage: $0 [--check]" >&2; exit 2 ;;
esac
