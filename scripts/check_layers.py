#!/usr/bin/env python3
"""Checks the include directions between the layers of core/ and the folders.

Every `#include "X/..."` of a file must name a layer its own layer may use.
Exits 1 and lists each offending line otherwise.
"""
import argparse
import pathlib
import re
import sys

# What each folder may include (besides itself). core/ layers first.
ALLOWED = {
    "core/base": set(),
    "core/world": {"core/base"},
    "core/nn": {"core/base"},
    "core/training": {"core/base", "core/nn"},
    "core/emulator": {"core/base", "core/world", "core/nn", "core/training"},
    "core/controller": {"core/base", "core/world", "core/nn", "core/training",
                        "core/emulator"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_of(path: str):
    """Returns the longest ALLOWED key that is a folder prefix of `path`."""
    best = None
    for layer in ALLOWED:
        if path.startswith(layer + "/") and (best is None or len(layer) > len(best)):
            best = layer
    return best


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", required=True)
    root = pathlib.Path(parser.parse_args().root)
    problems = []
    checked = 0
    for source in sorted((root / "core").rglob("*")):
        if source.suffix not in (".h", ".cc"):
            continue
        rel = source.relative_to(root).as_posix()
        own = layer_of(rel)
        if own is None:
            problems.append(f"{rel}: not inside a known layer of core/")
            continue
        checked += 1
        for number, line in enumerate(source.read_text().splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            target = match.group(1)
            if not target.startswith("core/"):
                continue
            other = layer_of(target)
            if other != own and other not in ALLOWED[own]:
                problems.append(f"{rel}:{number}: {own} may not include {target}")
    for p in problems:
        print(p)
    print(f"checked {checked} files, {len(problems)} problems")
    return 1 if problems or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
