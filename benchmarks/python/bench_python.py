#!/usr/bin/python3
"""Speed of the Python module (issue: "A Python module ..."), two figures:

1. complete() on a 3000-point view against the C++ call it makes: the wall time of the Python call
   minus the time spent inside the C++ function (argument conversion, the cloud's reader, the
   settings, observe_cloud and complete: everything `bench complete` runs after reading its file),
   median over repetitions; the target is at most 1 ms. The pipeline's own complete() time
   (Completion.timings total_ms) is printed beside it.
2. A Python loop over 100 simulated views: simulate + complete + metrics, wall time; target <= 10 s
   on 2 cores.

    scripts/python benchmarks/python/bench_python.py [--repeat 30] [--views 100] [--method ...]
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

import symgrasp


def can_mesh(radius=0.035, height=0.15, segments=64):
    """A closed can about +z in its object frame, metres (the household soda can's size)."""
    return symgrasp.revolved_mesh([(0, 0), (radius, 0), (radius, height), (0, height)], segments, name="bench/can")


def view_of(mesh, n):
    """n points of a simulated view (evenly spaced, as evenly_spaced thins), with its viewpoint and table."""
    for location in ("B3", "C3", "B2", "A3"):
        f = symgrasp.simulate(mesh, location)
        if f.view is not None and len(f.view) >= n:
            idx = (np.arange(n) * len(f.view)) // n
            return np.array(f.view.points[idx]), f.view.viewpoint, f.view.table
    raise SystemExit(f"no simulated view has {n} points")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--points", type=int, default=3000)
    p.add_argument("--repeat", type=int, default=30)
    p.add_argument("--views", type=int, default=100)
    p.add_argument("--method", default="superquadric+symmetry", choices=list(symgrasp.methods()))
    args = p.parse_args(argv)
    symgrasp.set_log_level("warn")
    mesh = can_mesh()
    points, viewpoint, table = view_of(mesh, args.points)

    overhead, cpp, pipeline = [], [], []
    for i in range(args.repeat + 3):
        start = time.perf_counter()
        c, cpp_ms = symgrasp._complete_timed(points, viewpoint, table=table, method=args.method)
        wall_ms = (time.perf_counter() - start) * 1e3
        if i < 3:
            continue  # warm-up
        overhead.append(wall_ms - cpp_ms)
        cpp.append(cpp_ms)
        pipeline.append(c.timings["total_ms"])
    # The public entry point is the same call (complete() and _complete_timed share the C++ function).
    start = time.perf_counter()
    c = symgrasp.complete(points, viewpoint, table=table, method=args.method)
    public_ms = (time.perf_counter() - start) * 1e3
    print(f"1. complete() on a {len(points)}-point view ({args.method}, {c.kind}, {c.status}), "
          f"median of {args.repeat}: C++ call {statistics.median(cpp):.2f} ms (of which pipeline::complete "
          f"{statistics.median(pipeline):.2f} ms), Python overhead {statistics.median(overhead) * 1e3:.0f} us "
          f"(max {max(overhead) * 1e3:.0f} us); symgrasp.complete() once: {public_ms:.2f} ms "
          f"[target: overhead <= 1 ms]")

    locations = ["A2", "A3", "A4", "B2", "B3", "B4", "C2", "C3", "C4", "D3"]

    def one_view(i):
        """simulate + complete + metrics of view i: (completed, accuracy_mm, seconds per step)."""
        t0 = time.perf_counter()
        f = symgrasp.simulate(mesh, locations[i % len(locations)], trial=i // len(locations))
        t1 = time.perf_counter()
        if f.view is None:
            return False, None, (t1 - t0, 0.0, 0.0)
        c = symgrasp.complete(f.view, table="view", method=args.method)
        t2 = time.perf_counter()
        acc = symgrasp.metrics(c, mesh, f.world_T_object)["accuracy_mm"] if c.completed else None
        return c.completed, acc, (t1 - t0, t2 - t1, time.perf_counter() - t2)

    start = time.perf_counter()
    serial = [one_view(i) for i in range(args.views)]
    loop_s = time.perf_counter() - start
    steps = [statistics.median(r[2][k] for r in serial) * 1e3 for k in range(3)]
    accuracy = [r[1] for r in serial if r[1] is not None]
    pad = os.environ.get("MALLOC_TOP_PAD_")
    print(f"   (glibc MALLOC_TOP_PAD_={pad or 'unset'}: scripts/python sets 64 MiB, docs/PYTHON.md Speed)")
    print(f"2. {args.views} simulated views in a Python loop (simulate + complete + metrics, {args.method}): "
          f"{loop_s:.2f} s on {os.cpu_count()} cores ({len(accuracy)} completed, mean accuracy "
          f"{statistics.mean(accuracy):.2f} mm; medians per view: simulate {steps[0]:.0f} ms, complete "
          f"{steps[1]:.0f} ms, metrics {steps[2]:.0f} ms) [target: <= 10 s on 2 cores]")
    # The same loop on two Python threads: each call releases the GIL, so the views overlap.
    from concurrent.futures import ThreadPoolExecutor
    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(one_view, range(args.views)))
    threaded_s = time.perf_counter() - start
    same = [r[:2] for r in threaded] == [r[:2] for r in serial]
    print(f"   the same {args.views} views on 2 Python threads: {threaded_s:.2f} s "
          f"(results identical to the serial loop: {same})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
