#!/usr/bin/python3
"""Complete one object's point cloud from a PLY file and plot the result.

    scripts/python examples/complete_ply.py CLOUD.ply --viewpoint -0.15,0,0.75 --table 0,0,1,0 --out out/
    scripts/python examples/complete_ply.py --demo --out out/     # simulates a capture first

The cloud is read with Open3D when it is importable, else with a small numpy PLY reader (binary
little endian or ASCII, x y z [nx ny nz]), else with symgrasp's own reader. It is completed by
symgrasp.complete() -- the call `bench complete --cloud CLOUD.ply` makes, with the same defaults --
and plotted with matplotlib (Agg backend) to OUT/completion.png; the completed points go to
OUT/completed.ply. Units: metres; the viewpoint and the table plane in the cloud's frame.
"""

import argparse
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import symgrasp  # noqa: E402


def read_ply_numpy(path):
    """(points, normals or None) of a PLY cloud's vertex element: binary little endian or ASCII."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header") + len(b"end_header")
    end = data.index(b"\n", end) + 1
    lines = data[:end].decode("ascii", "replace").splitlines()
    if not lines or lines[0].strip() != "ply":
        raise ValueError(f"{path}: not a PLY file")
    fmt, count, props, in_vertex = None, 0, [], False
    types = {"float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8", "uchar": "u1", "uint8": "u1",
             "char": "i1", "short": "<i2", "ushort": "<u2", "int": "<i4", "uint": "<u4"}
    for line in lines[1:]:
        w = line.split()
        if not w:
            continue
        if w[0] == "format":
            fmt = w[1]
        elif w[0] == "element":
            in_vertex = w[1] == "vertex"
            if in_vertex:
                count = int(w[2])
            elif not props:
                raise ValueError(f"{path}: the vertex element must come first")
        elif w[0] == "property" and in_vertex:
            if w[1] == "list":
                raise ValueError(f"{path}: list properties in the vertex element")
            props.append((w[2], types[w[1]]))
    if fmt == "binary_little_endian":
        v = np.frombuffer(data, dtype=np.dtype(props), count=count, offset=end)
        cols = {name: v[name].astype(np.float64) for name, _ in props}
    elif fmt == "ascii":
        table = np.loadtxt(data[end:].decode().splitlines()[:count], ndmin=2)
        cols = {name: table[:, i] for i, (name, _) in enumerate(props)}
    else:
        raise ValueError(f"{path}: PLY format {fmt} (binary_little_endian or ascii expected)")
    points = np.column_stack([cols["x"], cols["y"], cols["z"]])
    normals = np.column_stack([cols["nx"], cols["ny"], cols["nz"]]) if "nx" in cols else None
    return points, normals


def read_cloud(path):
    """The cloud's points (and normals): Open3D if importable, else numpy, else symgrasp."""
    try:
        import open3d as o3d
        pcd = o3d.io.read_point_cloud(str(path))
        points = np.asarray(pcd.points, dtype=np.float64)
        normals = np.asarray(pcd.normals, dtype=np.float64) if pcd.has_normals() else None
        return points, normals, "open3d " + o3d.__version__
    except ImportError:
        pass
    if str(path).lower().endswith(".ply"):
        try:
            points, normals = read_ply_numpy(path)
            return points, normals, "numpy"
        except (ValueError, KeyError):
            pass
    points, normals = symgrasp.read_cloud(path)
    return points, normals, "symgrasp.read_cloud"


def numbers(text, n, what):
    v = [float(x) for x in text.split(",")]
    if len(v) != n:
        raise SystemExit(f"{what}: expected {n} comma-separated numbers")
    return v


def demo_cloud(folder):
    """A simulated capture: `bench run` of the simulate experiment on the household soda can at C3,
    whose clouds/ folder holds the object's cloud as the Kinect and perception gave it."""
    config = os.path.join(folder, "demo.yaml")
    with open(config, "w") as f:
        f.write("experiment: simulate\nobjects: [soda_can]\nlocations: [C3]\noutputs: {figures: false}\n")
    symgrasp.run(config, out=os.path.join(folder, "run"), report=False)
    return os.path.join(folder, "run", "clouds", "soda_can_C3_t0.ply")


def plot(points, completion, path, title):
    fig = plt.figure(figsize=(11, 5))
    done = completion.points
    for k, (elev, azim) in enumerate([(25, 200), (10, 20)]):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        step = max(1, len(done) // 4000)
        if len(done) and completion.method != "visible-only":
            ax.scatter(*done[::step].T, s=1, c="tab:orange", label=f"completed ({completion.kind})")
        ax.scatter(*points[:: max(1, len(points) // 4000)].T, s=1, c="tab:blue", label="observed")
        both = np.vstack([points, done]) if len(done) else points
        centre, half = both.mean(axis=0), (both.max(axis=0) - both.min(axis=0)).max() / 2
        for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
            set_lim(c - half, c + half)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.view_init(elev=elev, azim=azim)
        if k == 0:
            ax.legend(loc="upper left", markerscale=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("cloud", nargs="?", help="the object's cloud (PLY; PCD or text through symgrasp's reader)")
    p.add_argument("--viewpoint", default=None, help="sensor position X,Y,Z in the cloud's frame, m (default 0,0,0; "
                   "the demo's camera -0.15,0,0.75)")
    p.add_argument("--table", default=None, help="table plane A,B,C,D in the cloud's frame, normal toward the "
                   "viewpoint (default: none; the demo's 0,0,1,0)")
    p.add_argument("--method", default="superquadric+symmetry", choices=list(symgrasp.methods()))
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default="complete_ply_out", help="folder for completion.png and completed.ply")
    p.add_argument("--demo", action="store_true", help="simulate a capture of the household soda can and complete it")
    args = p.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    if args.demo:
        args.cloud = demo_cloud(tempfile.mkdtemp(prefix="demo-", dir=args.out))
        args.viewpoint = args.viewpoint or "-0.15,0,0.75"
        args.table = args.table or "0,0,1,0"
        args.method = "extrusion" if args.method == p.get_default("method") else args.method
    if not args.cloud:
        p.error("give a CLOUD file or --demo")
    points, normals, reader = read_cloud(args.cloud)
    viewpoint = numbers(args.viewpoint, 3, "--viewpoint") if args.viewpoint else (0.0, 0.0, 0.0)
    table = numbers(args.table, 4, "--table") if args.table else None
    try:
        c = symgrasp.complete(points, viewpoint, table=table, method=args.method, normals=normals, seed=args.seed)
    except symgrasp.InputError as e:
        print(f"complete_ply: {e}", file=sys.stderr)
        return 2
    print(f"{args.cloud}: {len(points)} points read with {reader}; {c.method}: {c.kind}, {c.status}"
          f"{' (' + c.reason + ')' if c.reason else ''}, {len(c.points)} completed points, "
          f"{c.timings['total_ms']:.1f} ms")
    png = os.path.join(args.out, "completion.png")
    plot(points, c, png, f"{os.path.basename(args.cloud)}: {c.method} -> {c.kind} ({c.status})")
    if c.completed:
        symgrasp.write_cloud_ply(c.points, os.path.join(args.out, "completed.ply"), normals=c.normals,
                                 precision="float")
    print(f"wrote {png}" + (f" and {os.path.join(args.out, 'completed.ply')}" if c.completed else ""))
    return 0 if c.completed else 4


if __name__ == "__main__":
    sys.exit(main())
