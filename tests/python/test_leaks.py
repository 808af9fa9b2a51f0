"""No leak across the binding: 10 000 cheap calls and 200 completions grow the resident set by
less than 10 MB after a warm-up (arrays, capsules, exceptions, completions all freed)."""

import gc
import os

import numpy as np
import pytest

import symgrasp


def rss_mb():
    with open("/proc/self/statm") as f:
        resident = int(f.read().split()[1])
    return resident * os.sysconf("SC_PAGE_SIZE") / 2**20


def cheap_calls(can, view, completion, n):
    tiny_v = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0]], dtype=np.float64)
    tiny_f = np.array([[0, 1, 2]], dtype=np.int32)
    for _ in range(n):
        can.vertices.sum()
        view.points[0]
        completion.points[:1]
        completion.parameters
        symgrasp.Mesh(tiny_v, tiny_f).faces
        symgrasp.locations()
        try:
            symgrasp.complete(view.points, view.viewpoint, method="nonsense")
        except symgrasp.InputError:
            pass


def completions(view, n):
    for i in range(n):
        c = symgrasp.complete(view.points, view.viewpoint, view.table,
                              method="superquadric" if i % 2 else "extrusion")
        assert c.completed
        c.mesh.vertices, c.points


def test_no_leak_over_cheap_calls_and_completions(can, frame):
    view = frame.view
    completion = symgrasp.complete(view, table="view", method="extrusion")
    symgrasp.set_log_level("error")
    try:
        cheap_calls(can, view, completion, 1000)  # warm-up: allocator pools, caches, first-use statics
        completions(view, 20)
        gc.collect()
        before = rss_mb()
        cheap_calls(can, view, completion, 10000)
        completions(view, 200)
        gc.collect()
        grown = rss_mb() - before
    finally:
        symgrasp.set_log_level("info")
    assert grown < 10.0, f"resident set grew by {grown:.1f} MB"
