#!/usr/bin/python3
"""PyTorch peer of bench/training_benchmark.cc: one batch training cycle.

A cycle is what ours does (bench/README.md): forward over all N patterns
(tanh hidden layer, linear outputs, bias on both), backward of
E = 1/2 sum (y - d)^2, the whole-set gradient, one gradient-descent update.

Two variants are timed and both reported; the runner takes the faster:
  manual:   hand-written forward/backward on preallocated tensors with out=
            and in-place ops (no autograd, no allocation in the loop);
  autograd: nn.Linear + tanh, loss.backward(), torch.optim.SGD.

With --deep it also times the best recipes' deep per-sensor cycle: Adam
over minibatches of a tanh network with several hidden layers, then E over
the whole set (bench/training_benchmark.cc's DeepCycle).

Run with Debian's interpreter (/usr/bin/python3), which has python3-torch.
Prints one JSON object per line on stdout, plus a leading "env" object that
says which BLAS library and OpenBLAS kernel are loaded.
"""

import argparse
import ctypes
import json
import os
import sys
import time

import torch


def loaded_blas():
    """Returns the BLAS/LAPACK shared objects mapped into this process."""
    libs = []
    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1]
            name = os.path.basename(path)
            if ("blas" in name or "lapack" in name or "mkl" in name) \
                    and path not in libs:
                libs.append(path)
    return libs


class OpenBlas:
    """ctypes handle to the OpenBLAS that torch loaded (same instance)."""

    def __init__(self):
        self.lib = None
        for path in loaded_blas():
            if "openblas" in os.path.basename(path):
                self.lib = ctypes.CDLL(path)
                self.lib.openblas_get_corename.restype = ctypes.c_char_p
                self.lib.openblas_get_config.restype = ctypes.c_char_p
                self.path = path
                break

    def set_threads(self, n):
        if self.lib is not None:
            self.lib.openblas_set_num_threads(ctypes.c_int(n))

    def info(self):
        if self.lib is None:
            return {"openblas": None}
        return {
            "openblas": self.path,
            "openblas_core": self.lib.openblas_get_corename().decode(),
            "openblas_config": self.lib.openblas_get_config().decode(),
        }


def make_data(n_in, n_out, n, dtype, seed):
    gen = torch.Generator().manual_seed(seed)
    # Patterns are rows here (torch is row-major); inputs and targets in
    # [-1, 1] like the scaled patterns of docs/model.md §6.
    x = torch.rand(n, n_in, generator=gen, dtype=dtype) * 2 - 1
    t = torch.rand(n, n_out, generator=gen, dtype=dtype) * 2 - 1
    return x, t


class ManualCycle:
    """Forward/backward by hand on preallocated buffers (best footing)."""

    def __init__(self, n_in, n_hid, n_out, x, t, lr):
        dtype = x.dtype
        n = x.shape[0]
        p = n_hid * n_in + n_hid + n_out * n_hid + n_out
        gen = torch.Generator().manual_seed(7)
        self.params = (torch.rand(p, generator=gen, dtype=dtype) - 0.5) * 0.2
        self.grads = torch.zeros(p, dtype=dtype)

        def views(flat):
            o = 0
            w1 = flat[o:o + n_hid * n_in].view(n_hid, n_in)
            o += n_hid * n_in
            b1 = flat[o:o + n_hid]
            o += n_hid
            w2 = flat[o:o + n_out * n_hid].view(n_out, n_hid)
            o += n_out * n_hid
            b2 = flat[o:o + n_out]
            return w1, b1, w2, b2

        self.w1, self.b1, self.w2, self.b2 = views(self.params)
        self.g1, self.gb1, self.g2, self.gb2 = views(self.grads)
        self.x, self.t = x, t
        self.h = torch.empty(n, n_hid, dtype=dtype)
        self.y = torch.empty(n, n_out, dtype=dtype)
        self.dy = torch.empty(n, n_out, dtype=dtype)
        self.dh = torch.empty(n, n_hid, dtype=dtype)
        self.da = torch.empty(n, n_hid, dtype=dtype)
        self.alpha = -lr / n  # rates apply to the mean gradient (trainer.h)

    def __call__(self):
        torch.addmm(self.b1, self.x, self.w1.t(), out=self.h)
        self.h.tanh_()
        torch.addmm(self.b2, self.h, self.w2.t(), out=self.y)
        torch.sub(self.y, self.t, out=self.dy)
        torch.mm(self.dy.t(), self.h, out=self.g2)
        torch.sum(self.dy, 0, out=self.gb2)
        torch.mm(self.dy, self.w2, out=self.dh)
        torch.ops.aten.tanh_backward.grad_input(self.dh, self.h,
                                                grad_input=self.da)
        torch.mm(self.da.t(), self.x, out=self.g1)
        torch.sum(self.da, 0, out=self.gb1)
        self.params.add_(self.grads, alpha=self.alpha)


class AutogradCycle:
    """The idiomatic PyTorch loop: modules, autograd and torch.optim.SGD."""

    def __init__(self, n_in, n_hid, n_out, x, t, lr):
        torch.manual_seed(7)
        self.model = torch.nn.Sequential(
            torch.nn.Linear(n_in, n_hid), torch.nn.Tanh(),
            torch.nn.Linear(n_hid, n_out)).to(x.dtype)
        self.opt = torch.optim.SGD(self.model.parameters(), lr=lr)
        self.x, self.t = x, t
        self.n = x.shape[0]

    def __call__(self):
        self.opt.zero_grad(set_to_none=False)
        y = self.model(self.x)
        loss = (y - self.t).square().sum() * (0.5 / self.n)
        loss.backward()
        self.opt.step()


class DeepAdamCycle:
    """One trainer cycle of a deep per-sensor recipe: per minibatch,
    forward, backward of E = 1/2 sum (y - d)^2 over its rows (mean),
    torch.optim.Adam's step; then E over the whole set, forward only."""

    def __init__(self, sizes, x, t, minibatches):
        torch.manual_seed(7)
        layers = []
        for k in range(len(sizes) - 1):
            layers.append(torch.nn.Linear(sizes[k], sizes[k + 1]))
            if k + 2 < len(sizes):
                layers.append(torch.nn.Tanh())
        self.model = torch.nn.Sequential(*layers).to(x.dtype)
        # foreach: one fused update over all parameters (faster here).
        self.opt = torch.optim.Adam(self.model.parameters(), lr=1e-4,
                                    foreach=True)
        n = x.shape[0]
        # Row slices of row-major tensors: contiguous views, no copies.
        self.batches = [(x[n * b // minibatches:n * (b + 1) // minibatches],
                         t[n * b // minibatches:n * (b + 1) // minibatches])
                        for b in range(minibatches)]
        self.x, self.t = x, t

    def __call__(self):
        for xb, tb in self.batches:
            self.opt.zero_grad(set_to_none=False)
            loss = (self.model(xb) - tb).square().sum() * (
                0.5 / xb.shape[0])
            loss.backward()
            self.opt.step()
        with torch.no_grad():
            return (self.model(self.x) - self.t).square().sum().item()


class ForwardOnly:
    """Query throughput: forward pass only, into preallocated outputs."""

    def __init__(self, n_in, n_hid, n_out, x, t, lr):
        del t, lr
        self.cycle = ManualCycle(n_in, n_hid, n_out, x, x.new_zeros(
            x.shape[0], n_out), 0.0)

    def __call__(self):
        c = self.cycle
        with torch.no_grad():
            torch.addmm(c.b1, c.x, c.w1.t(), out=c.h)
            c.h.tanh_()
            torch.addmm(c.b2, c.h, c.w2.t(), out=c.y)


def self_check():
    """Returns the largest relative gradient error of ManualCycle.

    The reference sums broadcast products elementwise, so it runs no BLAS:
    a BLAS kernel that computes wrong results on this processor (as old
    OpenBLAS builds do on some, bench/README.md) shows up here.
    """
    worst = 0.0
    for dtype in (torch.float32, torch.float64):
        x, t = make_data(6, 34, 300, dtype, 3)
        c = ManualCycle(6, 40, 34, x, t, 0.0)
        c()

        def mm(a, b):  # a @ b without BLAS
            return (a.unsqueeze(2) * b.unsqueeze(0)).sum(1)

        h = torch.tanh(mm(x, c.w1.t()) + c.b1)
        dy = mm(h, c.w2.t()) + c.b2 - t
        da = mm(dy, c.w2) * (1 - h * h)
        for got, want in ((c.g2, mm(dy.t(), h)), (c.g1, mm(da.t(), x)),
                          (c.gb2, dy.sum(0)), (c.gb1, da.sum(0))):
            err = ((got - want).abs().max() / want.abs().max()).item()
            worst = max(worst, err)
    return worst


VARIANTS = {"manual": ManualCycle, "autograd": AutogradCycle,
            "forward": ForwardOnly}


def time_it(fn, min_time, warmup, repetitions):
    """Returns the median over repetitions of the mean seconds per call."""
    for _ in range(warmup):
        fn()
    means = []
    total = 0
    for _ in range(repetitions):
        mean, iters = time_once(fn, min_time)
        means.append(mean)
        total += iters
    means.sort()
    return means[len(means) // 2], total


def time_once(fn, min_time):
    iters = 0
    start = time.perf_counter()
    elapsed = 0.0
    # Batches grow so the clock is read rarely once the cycle is short.
    batch = 1
    while elapsed < min_time:
        for _ in range(batch):
            fn()
        iters += batch
        elapsed = time.perf_counter() - start
        if elapsed < min_time / 10:
            batch *= 2
    return elapsed / iters, iters


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", default="3-40-34,6-40-34,3-20-3")
    parser.add_argument("--patterns", default="400,4000,40000")
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--precisions", default="float,double")
    parser.add_argument("--variants", default="manual,autograd,forward")
    parser.add_argument("--deep", default="",
                        help="deep cycles SHAPE:ROWS:MINIBATCHES,... e.g. "
                        "5-64-64-1:816000:48 (float)")
    parser.add_argument("--min_time", type=float, default=0.5,
                        help="seconds timed per configuration")
    parser.add_argument("--warmup", type=int, default=3)
    parser.add_argument("--repetitions", type=int, default=1,
                        help="report the median of this many timings")
    args = parser.parse_args()

    blas = OpenBlas()
    env = {"kind": "env", "torch": torch.__version__,
           "python": sys.executable, "blas_libraries": loaded_blas(),
           "parallel_backend": torch.__config__.parallel_info().splitlines()
           [-1].strip()}
    env.update(blas.info())
    blas.set_threads(1)
    env["self_check_max_rel_error"] = self_check()
    for var in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS",
                "OMP_NUM_THREADS", "OMP_WAIT_POLICY", "LD_LIBRARY_PATH", "LD_PRELOAD",
                "MALLOC_ARENA_MAX", "MALLOC_TRIM_THRESHOLD_",
                "MALLOC_MMAP_THRESHOLD_", "MALLOC_TOP_PAD_"):
        env[var] = os.environ.get(var)
    print(json.dumps(env), flush=True)
    if not env["self_check_max_rel_error"] < 1e-3:
        sys.exit("torch_peer: gradients disagree with the BLAS-free reference "
                 "(max relative error %g): wrong BLAS kernel?" %
                 env["self_check_max_rel_error"])

    dtypes = {"float": torch.float32, "double": torch.float64}
    for threads in [int(v) for v in args.threads.split(",")]:
        # torch.set_num_threads sets ATen's OpenMP pool; OpenBLAS keeps its
        # own pthread pool, sized to all cores unless told otherwise.
        torch.set_num_threads(threads)
        blas.set_threads(threads)
        for spec in filter(None, args.deep.split(",")):
            shape, rows, minibatches = spec.split(":")
            sizes = [int(v) for v in shape.split("-")]
            x, t = make_data(sizes[0], sizes[-1], int(rows), torch.float32, 1)
            fn = DeepAdamCycle(sizes, x, t, int(minibatches))
            seconds, iters = time_it(fn, args.min_time, 1, args.repetitions)
            print(json.dumps({
                "kind": "result", "impl": "torch", "variant": "deep",
                "shape": shape, "n": int(rows),
                "minibatches": int(minibatches), "threads": threads,
                "precision": "float", "seconds_per_cycle": seconds,
                "iterations": iters}), flush=True)
        for precision in args.precisions.split(","):
            for shape in filter(None, args.shapes.split(",")):
                n_in, n_hid, n_out = (int(v) for v in shape.split("-"))
                for n in [int(v) for v in args.patterns.split(",")]:
                    x, t = make_data(n_in, n_out, n, dtypes[precision], 1)
                    for variant in args.variants.split(","):
                        fn = VARIANTS[variant](n_in, n_hid, n_out, x, t, 0.01)
                        seconds, iters = time_it(fn, args.min_time,
                                                 args.warmup,
                                                 args.repetitions)
                        print(json.dumps({
                            "kind": "result", "impl": "torch",
                            "variant": variant, "shape": shape, "n": n,
                            "threads": threads, "precision": precision,
                            "seconds_per_cycle": seconds,
                            "iterations": iters}), flush=True)


if __name__ == "__main__":
    main()
