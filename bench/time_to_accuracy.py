#!/usr/bin/python3
"""Time to accuracy from `roboemu train --watch --json` output.

Reads one file per preset (PRESET=FILE or PRESET@ENCODING=FILE arguments,
the latter for a preset trained with another encoding), each holding the JSON
lines the CLI printed: one curve point per line ({"cycle", "train_rms_pct",
"test_rms_pct", "elapsed_seconds", ...}), then the final job. Prints a markdown table:
per emulator, the wall time at which the job's test rms_pct first reached
the seed's Table 4.1 figure and the previous best figure, and the test
rms_pct at each checkpoint time.
"""
import argparse
import json
import sys

# The seed's Table 4.1 test rms_pct, and the best figures before this
# benchmark (scored on fresh 5,000-pattern test sets, 540 s per job).
SEED_FIGURE = {"en1": 0.94, "en2": 9.68, "en3": 14.2, "en4": 12.2,
               "dyn1": 0.18}
PREVIOUS_BEST = {"en1": 0.449, "en2": 0.999, "en3": 1.661, "en4": 2.534,
                 "dyn1": 0.049}


def read_points(path):
    points = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line.startswith("{"):
                continue
            obj = json.loads(line)
            if "elapsed_seconds" in obj and "test_rms_pct" in obj:
                points.append((float(obj["elapsed_seconds"]),
                               float(obj["test_rms_pct"])))
    return points


def first_time_at_or_below(points, figure):
    for seconds, rms in points:
        if rms <= figure:
            return seconds
    return None


def rms_at(points, seconds):
    """The latest test rms_pct at or before `seconds`; None when the run
    stopped well before then."""
    if points[-1][0] < 0.95 * seconds:
        return None
    reached = [rms for t, rms in points if t <= seconds]
    return reached[-1] if reached else None


def fmt(value, digits):
    return "-" if value is None else f"{value:.{digits}f}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--checkpoints", default="60,180,600")
    parser.add_argument("runs", nargs="+", help="PRESET[@ENCODING]=FILE")
    args = parser.parse_args()
    checkpoints = [float(s) for s in args.checkpoints.split(",")]
    header = ["emulator", "preset", "s to seed's figure",
              "s to previous best"]
    header += [f"test rms_pct at {c:g} s" for c in checkpoints]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for run in args.runs:
        label, path = run.split("=", 1)
        preset, _, encoding = label.partition("@")
        emulator = preset.replace("best_", "")
        points = read_points(path)
        if not points:
            print(f"time_to_accuracy: no curve points in {path}",
                  file=sys.stderr)
            return 1
        row = [emulator, f"{preset} with {encoding}" if encoding else preset,
               f"{fmt(first_time_at_or_below(points, SEED_FIGURE[emulator]), 1)}"
               f" (<= {SEED_FIGURE[emulator]:g})",
               f"{fmt(first_time_at_or_below(points, PREVIOUS_BEST[emulator]), 1)}"
               f" (<= {PREVIOUS_BEST[emulator]:g})"]
        row += [fmt(rms_at(points, c), 3) for c in checkpoints]
        print("| " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
