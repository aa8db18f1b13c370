#!/usr/bin/python3
"""Runs ours, the PyTorch peer and the FANN peer and prints one table.

Usage: bench/run_training_bench.sh BUILD_DIR [--markdown FILE] [options]

Builds nothing: BUILD_DIR must hold bench/roboemu_training_benchmark and,
optionally, bench/fann_peer_float and bench/fann_peer_double (targets of
bench/CMakeLists.txt). See bench/README.md for what is measured and how the
floating-point operations are counted.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

BENCH_DIR = os.path.dirname(os.path.abspath(__file__))
OPENBLAS_DIR = "/usr/lib/x86_64-linux-gnu/openblas-pthread"


def cycle_flops(shape, n):
    """Nominal flops of one training cycle (bench/README.md, 'Flops')."""
    i, h, o = shape
    per_pattern = 4 * i * h + 6 * h * o + 5 * h + 3 * o
    params = h * i + h + o * h + o
    return n * per_pattern + 2 * params


def deep_cycle_flops(sizes, n, minibatches):
    """Nominal flops of one deep Adam cycle (training_benchmark.cc's
    DeepCycleFlops): per row forward, error, every layer's gradient, the
    back-propagation above the first layer, tanh' (3 per hidden unit) and
    the forward pass for the cycle's E; 2 per parameter per minibatch."""
    forward = sum(2 * a * b + b for a, b in zip(sizes, sizes[1:]))
    backprop = sum(2 * a * b for a, b in zip(sizes[1:], sizes[2:]))
    hidden = sum(sizes[1:-1])
    per_row = 3 * forward + 2 * sizes[-1] + backprop + 3 * hidden
    params = sum((a + 1) * b for a, b in zip(sizes, sizes[1:]))
    return n * per_row + 2 * params * minibatches


def parse_deep(text):
    """'5-64-64-1:816000:48,...' -> [(shape, rows, minibatches), ...]"""
    out = []
    for spec in filter(None, text.split(",")):
        shape, rows, minibatches = spec.split(":")
        out.append((shape, int(rows), int(minibatches)))
    return out


def forward_flops(shape, n):
    i, h, o = shape
    return n * (2 * i * h + h + 2 * h * o + o)


def parse_shape(text):
    return tuple(int(v) for v in text.split("-"))


def log(message):
    print(message, file=sys.stderr, flush=True)


def run_ours(binary, args):
    """Runs the Google Benchmark binary; returns (results, context)."""
    filters = []
    shapes = "|".join(s for s in args.shapes.split(","))
    patterns = "|".join(args.patterns.split(","))
    threads = "|".join(args.threads.split(","))
    precisions = "|".join(args.precisions.split(","))
    filters.append("^TrainCycle/(%s)/(%s)/N:(%s)/threads:(%s)(/|$)" %
                   (precisions, shapes, patterns, threads))
    filters.append("^Forward/[a-zA-Z]+/(%s)/(%s)/N:(%s)(/|$)" %
                   (precisions, shapes, patterns))
    deep = parse_deep(args.deep)
    if deep:
        filters.append("^DeepCycle/float/(%s)/N:(%s)/mb:(%s)/threads:(%s)"
                       "(/|$)" % ("|".join(d[0] for d in deep),
                                  "|".join(str(d[1]) for d in deep),
                                  "|".join(str(d[2]) for d in deep), threads))
    if not args.no_peak:
        filters.append("^GemmPeak/(%s)/" % ("|".join(
            set(args.precisions.split(",")) | ({"float"} if deep else set()))))
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as out:
        out_path = out.name
    cmd = [binary, "--benchmark_format=json",
           "--benchmark_filter=" + "|".join("(%s)" % f for f in filters),
           "--benchmark_min_time=%g" % args.min_time,
           "--benchmark_repetitions=%d" % args.repetitions,
           "--benchmark_report_aggregates_only=%s" %
           ("true" if args.repetitions > 1 else "false")]
    log("ours: " + " ".join(cmd))
    with open(out_path, "w") as out:
        subprocess.run(cmd, stdout=out, check=True)
    with open(out_path) as f:
        data = json.load(f)
    os.unlink(out_path)
    results = {}
    peaks = {}
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    for b in data["benchmarks"]:
        if args.repetitions > 1 and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        seconds = b["real_time"] * scale[b["time_unit"]]
        m = re.match(r"TrainCycle/(\w+)/([\d-]+)/N:(\d+)/threads:(\d+)", name)
        if m:
            key = ("train", m.group(2), int(m.group(3)), int(m.group(4)),
                   m.group(1))
            results[key] = seconds
            continue
        m = re.match(r"DeepCycle/(\w+)/([\d-]+)/N:(\d+)/mb:\d+/threads:(\d+)",
                     name)
        if m:
            results[("deep", m.group(2), int(m.group(3)), int(m.group(4)),
                     m.group(1))] = seconds
            continue
        m = re.match(r"Forward/(\w+)/(\w+)/([\d-]+)/N:(\d+)", name)
        if m:
            results[("forward", m.group(3), int(m.group(4)), 1,
                     m.group(2))] = (seconds, m.group(1))
            continue
        m = re.match(r"GemmPeak/(\w+)/(\d+)", name)
        if m:
            peaks[m.group(1)] = b["GFLOPS"]
    return results, peaks, data.get("context", {})


def peer_env(args):
    env = dict(os.environ)
    # Torch links libblas.so.3 through Debian's alternatives; putting the
    # OpenBLAS (pthread) directory first selects OpenBLAS whatever the
    # alternative points to. torch_peer.py prints what was really loaded.
    env["LD_LIBRARY_PATH"] = OPENBLAS_DIR + (
        ":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    # glibc keeps freed buffers instead of returning them to the kernel and
    # faulting them in again next cycle (autograd allocates every cycle).
    # 32 MiB is the largest mmap threshold glibc accepts; every tensor here
    # is smaller, so all come from the heap, which is never trimmed.
    env["MALLOC_MMAP_THRESHOLD_"] = str(32 << 20)
    env["MALLOC_TRIM_THRESHOLD_"] = str(1 << 34)
    env["MALLOC_TOP_PAD_"] = str(256 << 20)
    env.pop("OPENBLAS_NUM_THREADS", None)  # set per run via openblas API
    env.pop("OMP_NUM_THREADS", None)       # set per run via torch API
    # ATen's OpenMP workers spin after each parallel region while OpenBLAS's
    # own pthreads want the same cores: with 2 threads on 2 cores the
    # default (spinning) policy made a cycle 10 to 50 times slower than with
    # 1 thread. Passive waiting removes that.
    env["OMP_WAIT_POLICY"] = "PASSIVE"
    if not args.keep_openblas_coretype:
        env.pop("OPENBLAS_CORETYPE", None)
        env.pop("OPENBLAS_L2_SIZE", None)
    return env


def torch_installed():
    return subprocess.run(["/usr/bin/python3", "-c", "import torch"],
                          stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0


def run_torch(args):
    if not torch_installed():
        log("torch: PyTorch is not installed for /usr/bin/python3 "
            "(scripts/setup.sh --bench installs it); peer skipped")
        return {}, {}
    cmd = ["/usr/bin/python3", os.path.join(BENCH_DIR, "peers", "torch_peer.py"),
           "--shapes", args.shapes, "--patterns", args.patterns,
           "--threads", args.threads, "--precisions", args.precisions,
           "--deep", args.deep,
           "--min_time", str(args.min_time),
           "--repetitions", str(args.repetitions)]
    log("torch: " + " ".join(cmd))
    proc = subprocess.run(cmd, env=peer_env(args), stdout=subprocess.PIPE,
                          text=True, check=True)
    results = {}
    env_info = {}
    for line in proc.stdout.splitlines():
        rec = json.loads(line)
        if rec["kind"] == "env":
            env_info = rec
            continue
        kind = {"forward": "forward", "deep": "deep"}.get(rec["variant"],
                                                         "train")
        key = (kind, rec["shape"], rec["n"], rec["threads"], rec["precision"])
        value = (rec["seconds_per_cycle"], rec["variant"])
        # The table takes the faster of the two training variants.
        if key not in results or value[0] < results[key][0]:
            results[key] = value
        results[key + (rec["variant"],)] = value
    return results, env_info


def run_fann(build_dir, args):
    results = {}
    for precision in args.precisions.split(","):
        binary = os.path.join(build_dir, "bench", "fann_peer_" + precision)
        if not os.path.exists(binary):
            log("fann: %s not built (FANN missing: scripts/setup.sh --bench "
                "installs it, then re-run cmake); peer skipped" % binary)
            continue
        cmd = [binary, "--shapes=" + args.shapes,
               "--patterns=" + args.patterns,
               "--min_time=%g" % args.min_time,
               "--repetitions=%d" % args.repetitions]
        log("fann: " + " ".join(cmd))
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, text=True,
                              check=True)
        for line in proc.stdout.splitlines():
            rec = json.loads(line)
            results[("train", rec["shape"], rec["n"], 1, rec["precision"])] = \
                rec["seconds_per_cycle"]
    return results


def read_cmake_cache(build_dir):
    values = {}
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(r"([A-Za-z_]+):[A-Z]+=(.*)$", line.strip())
                if m:
                    values[m.group(1)] = m.group(2)
    except OSError:
        pass
    return values


def fmt_ms(seconds):
    if seconds is None:
        return "-"
    ms = seconds * 1e3
    return "%.3f" % ms if ms < 10 else "%.1f" % ms


def fmt_ratio(num, den):
    if num is None or den is None:
        return "-"
    return "%.2f" % (num / den)


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---:" if i else "---" for i in range(len(header)))
             + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(
        description="Training-cycle benchmark: ours vs PyTorch vs FANN.")
    parser.add_argument("build_dir")
    parser.add_argument("--markdown", help="also write the report here")
    parser.add_argument("--shapes", default="3-40-34,6-40-34,3-20-3")
    parser.add_argument("--patterns", default="400,4000,40000")
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--precisions", default="float,double")
    parser.add_argument("--deep",
                        default="5-64-64-1:816000:96,17-96-96-2:544000:32",
                        help="deep per-sensor cycles SHAPE:ROWS:MINIBATCHES "
                        "(best_en1, best_en3; float); empty to skip")
    parser.add_argument("--min_time", type=float, default=0.2,
                        help="seconds timed per configuration and repetition")
    parser.add_argument("--repetitions", type=int, default=3,
                        help="each time is the median of this many")
    parser.add_argument("--quick", action="store_true",
                        help="tiny run to check the pipeline (N=400 only, "
                        "min_time 0.01, 1 repetition, no GEMM peak)")
    parser.add_argument("--no_peak", action="store_true")
    parser.add_argument("--no_torch", action="store_true")
    parser.add_argument("--no_fann", action="store_true")
    parser.add_argument("--keep_openblas_coretype", action="store_true",
                        help="keep OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE for "
                        "the PyTorch peer (by default both are unset "
                        "together, in its process only)")
    args = parser.parse_args()
    if args.quick:
        args.patterns = "400"
        args.min_time = 0.01
        args.repetitions = 1
        args.no_peak = True
        args.deep = ""

    started = time.time()
    binary = os.path.join(args.build_dir, "bench", "roboemu_training_benchmark")
    if not os.path.exists(binary):
        sys.exit("%s not found: build target roboemu_training_benchmark "
                 "first" % binary)
    ours, peaks, context = run_ours(binary, args)
    torch_res, torch_env = ({}, {}) if args.no_torch else run_torch(args)
    fann = {} if args.no_fann else run_fann(args.build_dir, args)

    out = []
    out.append("# Training-cycle benchmark\n")
    out.append("One batch training cycle: forward over all N patterns, "
               "backward, whole-set gradient, one weight update "
               "(bench/README.md). Times are the median of %d repetitions "
               "of >= %g s each; ratios > 1 mean ours is faster.\n" %
               (args.repetitions, args.min_time))
    cache = read_cmake_cache(args.build_dir)
    out.append("- machine: %s CPUs at %s MHz, load average %s at start" % (
        context.get("num_cpus", "?"), context.get("mhz_per_cpu", "?"),
        ", ".join("%.2f" % v for v in context.get("load_avg", []))))
    out.append("- ours: %s build, %s, ROBOEMU_NATIVE=%s (-march=native), "
               "CMAKE_CXX_FLAGS='%s'" % (
                   cache.get("CMAKE_BUILD_TYPE", "?"),
                   cache.get("CMAKE_CXX_COMPILER", "?"),
                   cache.get("ROBOEMU_NATIVE", "?"),
                   cache.get("CMAKE_CXX_FLAGS", "")))
    env_keys = ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
    out.append("- PyTorch peer environment: OMP_WAIT_POLICY=PASSIVE, "
               "MALLOC_MMAP_THRESHOLD_/TRIM_THRESHOLD_/TOP_PAD_ set, "
               "LD_LIBRARY_PATH=%s first (bench/README.md)" % OPENBLAS_DIR)
    out.append("- environment: " + ", ".join(
        "%s=%s" % (k, os.environ.get(k, "(unset)")) for k in env_keys) +
        ("; both unset for the PyTorch peer" if not args.keep_openblas_coretype
         else "; kept for the PyTorch peer"))
    if torch_env:
        out.append("- PyTorch %s, BLAS loaded: %s (kernel %s), %s" % (
            torch_env.get("torch"), torch_env.get("openblas") or
            ", ".join(torch_env.get("blas_libraries", [])),
            torch_env.get("openblas_core"), torch_env.get("parallel_backend")))
        out.append("- PyTorch gradient vs a BLAS-free reference: max relative "
                   "error %.1e" % torch_env.get("self_check_max_rel_error"))
    for precision in args.precisions.split(","):
        if precision in peaks:
            out.append("- single-core peak (Eigen %s GEMM 2048^3, 1 thread): "
                       "**%.1f GFLOP/s**" % (precision, peaks[precision]))
    out.append("")

    header = ["shape", "N", "thr", "prec", "ours ms", "PyTorch ms",
              "FANN ms", "PyTorch/ours", "FANN/ours", "ours GFLOP/s",
              "ours % peak"]
    rows = []
    for shape in args.shapes.split(","):
        for n in [int(v) for v in args.patterns.split(",")]:
            for threads in [int(v) for v in args.threads.split(",")]:
                for precision in args.precisions.split(","):
                    key = ("train", shape, n, threads, precision)
                    t_ours = ours.get(key)
                    t_torch = torch_res.get(key, (None, None))[0]
                    variant = torch_res.get(key, (None, ""))[1]
                    t_fann = fann.get(key)
                    gflops = (cycle_flops(parse_shape(shape), n) / t_ours / 1e9
                              if t_ours else None)
                    peak = peaks.get(precision)
                    pct = ("%.1f" % (100 * gflops / (peak * threads))
                           if gflops and peak else "-")
                    rows.append([
                        shape, n, threads, precision, fmt_ms(t_ours),
                        fmt_ms(t_torch) + (" (%s)" % variant[0]
                                           if variant else ""),
                        fmt_ms(t_fann), fmt_ratio(t_torch, t_ours),
                        fmt_ratio(t_fann, t_ours),
                        "%.1f" % gflops if gflops else "-", pct])
    out.append("## ms per training cycle\n")
    out.append(table(header, rows))
    out.append("\nPyTorch: the faster of (m) manual out=/in-place ops and (a) "
               "autograd + torch.optim.SGD. FANN 2.2 is single-threaded: it "
               "appears in the 1-thread rows only. % peak = GFLOP/s / "
               "(threads x single-core peak of that precision).\n")

    rows = []
    for shape, n, minibatches in parse_deep(args.deep):
        for threads in [int(v) for v in args.threads.split(",")]:
            key = ("deep", shape, n, threads, "float")
            t_ours = ours.get(key)
            t_torch = torch_res.get(key, (None,))[0]
            gflops = (deep_cycle_flops(parse_shape(shape), n, minibatches) /
                      t_ours / 1e9 if t_ours else None)
            peak = peaks.get("float")
            rows.append([
                shape, n, minibatches, threads, fmt_ms(t_ours),
                fmt_ms(t_torch), fmt_ratio(t_torch, t_ours),
                "%.1f" % gflops if gflops else "-",
                "%.1f" % (100 * gflops / (peak * threads))
                if gflops and peak else "-"])
    if rows:
        out.append("## Deep per-sensor cycle (best recipes), float\n")
        out.append(table(["shape", "rows", "minibatches", "thr", "ours ms",
                          "PyTorch ms", "PyTorch/ours", "ours GFLOP/s",
                          "ours % peak"], rows))
        out.append("\nOne Adam cycle of the trainer: per minibatch forward, "
                   "backward and the update, then E over all rows. PyTorch: "
                   "nn.Linear/nn.Tanh, autograd, torch.optim.Adam(foreach) "
                   "on the same row slices. % peak = GFLOP/s / (threads x "
                   "single-core float peak).\n")

    n_max = max(int(v) for v in args.patterns.split(","))
    thread_list = [int(v) for v in args.threads.split(",")]
    if len(thread_list) > 1:
        t_lo, t_hi = min(thread_list), max(thread_list)
        rows = []
        for shape in args.shapes.split(","):
            for precision in args.precisions.split(","):
                lo = ("train", shape, n_max, t_lo, precision)
                hi = ("train", shape, n_max, t_hi, precision)
                rows.append([shape, precision,
                             fmt_ratio(ours.get(lo), ours.get(hi)),
                             fmt_ratio(torch_res.get(lo, (None,))[0],
                                       torch_res.get(hi, (None,))[0])])
        out.append("## %d -> %d thread speedup at N = %d\n" % (t_lo, t_hi,
                                                               n_max))
        out.append(table(["shape", "prec", "ours", "PyTorch"], rows))
        out.append("")

    rows = []
    for shape in args.shapes.split(","):
        for n in [int(v) for v in args.patterns.split(",")]:
            for precision in args.precisions.split(","):
                key = ("forward", shape, n, 1, precision)
                if key not in ours:
                    continue
                t_ours, what = ours[key]
                t_torch = torch_res.get(key, (None,))[0]
                rows.append([
                    shape, n, precision, what, "%.2f" % (n / t_ours / 1e6),
                    "%.2f" % (n / t_torch / 1e6) if t_torch else "-",
                    fmt_ratio(t_torch, t_ours),
                    "%.1f" % (forward_flops(parse_shape(shape), n) / t_ours /
                              1e9)])
    if rows:
        out.append("## Forward pass (query throughput), 1 thread\n")
        out.append(table(["shape", "N", "prec", "ours via", "ours Mpat/s",
                          "PyTorch Mpat/s", "PyTorch/ours", "ours GFLOP/s"],
                         rows))
        out.append("")
    out.append("Total benchmark time: %.0f s." % (time.time() - started))
    report = "\n".join(out) + "\n"
    sys.stdout.write(report)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(report)
        log("wrote " + args.markdown)


if __name__ == "__main__":
    main()
