#!/usr/bin/python3
"""Trains the en1 emulator briefly, shows its error curve and queries it.

    PYTHONPATH=clients/python:build/clients/python/stubs \\
        /usr/bin/python3 clients/python/examples/train_en1.py \\
        --server HOST:PORT

The curve is saved as a PNG when matplotlib is importable, else printed.
The query compares the emulator's right-sensor readings along a line of
poses with the exact ones of the Simulator.
"""

import argparse

import numpy as np

import roboemu


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051")
    parser.add_argument("--tls-ca", help="PEM CA file: connect with TLS")
    parser.add_argument("--token-file", help="bearer token file (with TLS)")
    parser.add_argument("--cycles", type=int, default=300)
    parser.add_argument("--plot", default="en1_curve.png",
                        help="PNG of the curve (with matplotlib)")
    args = parser.parse_args()
    token = None
    if args.token_file:
        with open(args.token_file) as f:
            token = f.read().strip()

    with roboemu.Client(args.server, token=token, tls_ca=args.tls_ca,
                        timeout=60) as client:
        job_id = client.start_job("en1v4", max_cycles=args.cycles,
                                  display_name="train_en1 example")
        print(f"job {job_id}")
        curve = list(client.watch(job_id))
        job = client.wait(job_id)
        print(f"{roboemu.JobState.Name(job.state)} after {job.cycles} "
              f"cycles: train {job.train_rms_pct:.3g}%, "
              f"test {job.test_rms_pct:.3g}%, model {job.model_id}")
        show_curve(curve, args.plot)

        # Poses at x = 3, theta = 0.2, from the wall outwards.
        poses = np.column_stack([np.full(6, 3.0), np.linspace(0.5, 4.5, 6),
                                 np.full(6, 0.2)])
        predicted = client.query(job.model_id, poses)
        exact = client.simulate_sensors(poses)
        print("     y  sensor 0: emulated   exact")
        for pose, p, e in zip(poses, predicted, exact):
            print(f"{pose[1]:6.2f}  {p[0]:18.3f} {e[0]:7.3f}")


def show_curve(curve, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib import pyplot
    except ImportError:
        # About 20 lines, the last point's included.
        shown = curve[::max(1, len(curve) // 20)]
        if curve and shown[-1] is not curve[-1]:
            shown.append(curve[-1])
        print(" cycle  train rms_pct")
        for point in shown:
            print(f"{point.cycle:6d}  {point.train_rms_pct:10.4g}")
        return
    figure, axes = pyplot.subplots()
    axes.semilogy([p.cycle for p in curve], [p.train_rms_pct for p in curve],
                  label="train")
    axes.set_xlabel("cycle")
    axes.set_ylabel("rms_pct")
    axes.set_title("en1v4")
    axes.legend()
    figure.savefig(path)
    print(f"curve saved to {path}")


if __name__ == "__main__":
    main()
