"""Shared fixtures of the symgrasp Python tests: the bench executable, a procedural can written as an
OBJ (no shared meshes needed), its simulated frame, and helpers that read bench's output files."""

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import symgrasp

SOURCE = Path(os.environ.get("SYMGRASP_SOURCE_DIR", Path(__file__).resolve().parents[2]))


def bench_path():
    exe = os.environ.get("SYMGRASP_BENCH")
    if exe and os.path.exists(exe):
        return exe
    for build in ("build-py", "build"):
        candidate = SOURCE / build / "bin" / "bench"
        if candidate.exists():
            return str(candidate)
    pytest.skip("no bench executable (set SYMGRASP_BENCH or build with scripts/build)")


def run_bench(*args, check=None):
    """Runs bench; returns (exit code, the error lines' messages without the log prefix)."""
    r = subprocess.run([bench_path(), *map(str, args)], capture_output=True, text=True, timeout=300)
    errors = [re.sub(r"^\[[0-9:.]+\] \[error\] ", "", line) for line in r.stderr.splitlines() if "[error]" in line]
    if check is not None and r.returncode != check:
        raise AssertionError(f"bench {' '.join(map(str, args))}: exit {r.returncode}, expected {check}\n{r.stderr}")
    return r.returncode, errors


def shared_meshes():
    """The shared meshes folder ($SYMGRASP_MESHES, else ../shared/meshes beside the checkout), or skip."""
    for folder in (os.environ.get("SYMGRASP_MESHES"), SOURCE.parent / "shared" / "meshes"):
        if folder and (Path(folder) / "MANIFEST.yaml").exists():
            return Path(folder)
    pytest.skip("no shared meshes: set SYMGRASP_MESHES or provide ../shared/meshes (MANIFEST.yaml)")


def write_cylinder_obj(path, radius=0.03, height=0.12, segments=48):
    """A closed cylinder about +z (a can 60 mm across, 120 mm tall), outward faces, as an OBJ in metres."""
    v = [(0.0, 0.0, 0.0), (0.0, 0.0, height)]
    for k in range(segments):
        a = 2 * math.pi * k / segments
        v.append((radius * math.cos(a), radius * math.sin(a), 0.0))
        v.append((radius * math.cos(a), radius * math.sin(a), height))
    f = []
    for k in range(segments):
        b0, t0 = 2 + 2 * k, 3 + 2 * k
        b1, t1 = 2 + 2 * ((k + 1) % segments), 3 + 2 * ((k + 1) % segments)
        f += [(b0, b1, t1), (b0, t1, t0), (0, b1, b0), (1, t0, t1)]
    with open(path, "w") as out:
        out.write("# test can\n")
        for p in v:
            out.write("v %.9g %.9g %.9g\n" % p)
        for t in f:
            out.write("f %d %d %d\n" % tuple(i + 1 for i in t))
    return path


def read_mesh_ply(path):
    """bench's mesh.ply (binary little endian, float x y z, uchar-counted int faces) as numpy arrays."""
    data = Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    nv = int(re.search(r"element vertex (\d+)", header).group(1))
    nf = int(re.search(r"element face (\d+)", header).group(1))
    assert "property float x" in header
    vertices = np.frombuffer(data, dtype="<f4", count=3 * nv, offset=end).reshape(nv, 3)
    faces = np.frombuffer(data, dtype=np.dtype([("n", "u1"), ("i", "<i4", 3)]), count=nf, offset=end + 12 * nv)
    assert (faces["n"] == 3).all()
    return vertices, faces["i"]


@pytest.fixture(scope="session")
def can_path(tmp_path_factory):
    return write_cylinder_obj(tmp_path_factory.mktemp("meshes") / "can.obj")


@pytest.fixture(scope="session")
def can(can_path):
    return symgrasp.load_mesh(can_path, units="m")


@pytest.fixture(scope="session")
def frame(can):
    f = symgrasp.simulate(can, "C3", seed=1)
    assert f.view is not None, f.reason
    return f


@pytest.fixture
def bench_json():
    def load(path):
        with open(path) as f:
            return json.load(f)
    return load


def pytest_report_header(config):
    return f"symgrasp {symgrasp.__version__} ({symgrasp.build_info()['revision']}) from {symgrasp.__file__}; python {sys.version.split()[0]}"
