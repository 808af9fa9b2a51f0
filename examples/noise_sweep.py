#!/usr/bin/python3
"""Sweep the simulated Kinect's depth noise and plot completeness against it.

    scripts/python examples/noise_sweep.py --out out/                    # a 60 mm can, extrusion
    scripts/python examples/noise_sweep.py --mesh mug.obj --method superquadric+symmetry --out out/

For each noise level the object is simulated at a table location (symgrasp.simulate: the
`simulate` experiment's frame, seeded as `bench run` seeds it), completed from the perceived View
with its perceived table (symgrasp.complete, as every experiment completes) and compared with the
true mesh (symgrasp.metrics: completeness = true surface -> completion, mm). The noise parameter is
the "disparity" model's k of sigma_z = k z^2 (Khoshelham & Elberink 2012; the config key
`sensor.khoshelham_k`, default 1.425e-3 1/m), shown as sigma_z at 1 m in mm. Writes OUT/noise_sweep.png
and OUT/noise_sweep.csv.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import symgrasp  # noqa: E402


def can_mesh(radius=0.03, height=0.12, segments=64):
    """A closed can about +z in its object frame (resting on z = 0, centred), metres."""
    return symgrasp.revolved_mesh([(0, 0), (radius, 0), (radius, height), (0, height)], segments, name="example/can")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--mesh", help="the object's mesh file (default: a procedural can 60 mm across)")
    p.add_argument("--units", default="auto", help="units of --mesh: auto | mm | cm | m")
    p.add_argument("--method", default="extrusion", choices=list(symgrasp.methods()))
    p.add_argument("--location", default="C3")
    p.add_argument("--sigma-mm", default="0,0.5,1,1.425,2,2.5",
                   help="noise levels: sigma_z at 1 m, mm (1.425 is the Kinect's), comma-separated. From about 3 mm "
                   "(twice the Kinect's) the noisy table top rises into perception's object band and the object's "
                   "cluster swallows the table (see the points column)")
    p.add_argument("--trials", type=int, default=3, help="simulated frames per level")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--quick", action="store_true", help="three levels, two trials (the CTest run)")
    p.add_argument("--out", default="noise_sweep_out")
    args = p.parse_args(argv)
    if args.quick:
        args.sigma_mm, args.trials = "0,1.425,2.5", 2
    levels = [float(x) for x in args.sigma_mm.split(",")]
    mesh = symgrasp.load_mesh(args.mesh, units=args.units) if args.mesh else can_mesh()
    os.makedirs(args.out, exist_ok=True)
    symgrasp.set_log_level("warn")
    rows = []
    for sigma in levels:
        k = sigma * 1e-3  # sigma_z = k z^2: at z = 1 m, sigma_z = k (m)
        for trial in range(args.trials):
            f = symgrasp.simulate(mesh, args.location, seed=args.seed, trial=trial,
                                  noise="disparity" if sigma > 0 else "none", sensor={"khoshelham_k": k})
            row = {"sigma_1m_mm": sigma, "khoshelham_k": k, "trial": trial, "points": 0, "status": "failed",
                   "completeness_mm": math.nan, "accuracy_mm": math.nan, "chamfer_l1_sum_mm": math.nan}
            if f.view is None:
                row["reason"] = f.reason
            else:
                c = symgrasp.complete(f.view, table="view", method=args.method, seed=args.seed)
                row.update(points=len(f.view), status=c.status, reason=c.reason)
                if c.completed:
                    m = symgrasp.metrics(c, mesh, f.world_T_object, seed=args.seed)
                    row.update({key: m[key] for key in ("completeness_mm", "accuracy_mm", "chamfer_l1_sum_mm")})
            rows.append(row)
            print(f"sigma {sigma:5.2f} mm at 1 m, trial {trial}: {row['status']:8s} completeness "
                  f"{row['completeness_mm']:.2f} mm, accuracy {row['accuracy_mm']:.2f} mm")
    with open(os.path.join(args.out, "noise_sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) + (["reason"] if "reason" not in rows[0] else []))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for key, label in (("completeness_mm", "completeness (true surface -> completion)"),
                       ("accuracy_mm", "accuracy (completion -> true surface)")):
        mean = [np.nanmean([r[key] for r in rows if r["sigma_1m_mm"] == s] or [np.nan]) for s in levels]
        std = [np.nanstd([r[key] for r in rows if r["sigma_1m_mm"] == s] or [np.nan]) for s in levels]
        ax.errorbar(levels, mean, yerr=std, marker="o", capsize=3, label=label)
    ax.axvline(1.425, color="grey", linestyle=":", label="Kinect v1 (Khoshelham & Elberink)")
    ax.set_xlabel("depth noise $\\sigma_z$ at 1 m (mm)")
    ax.set_ylabel("mean distance (mm)")
    ax.set_title(f"{mesh.name} at {args.location}, {args.method}: {args.trials} frames per level")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(args.out, "noise_sweep.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {png} and {os.path.join(args.out, 'noise_sweep.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
