"""symgrasp: shape completion and grasp planning from single depth views.

The Python face of the `bench` harness (docs/PYTHON.md): the same functions `bench` calls, with the
same defaults and the same random streams, numpy in and numpy out.

Units are SI (metres, radians) inside, milliseconds for timings; metric names carry their unit
(``accuracy_mm``). Frames follow docs/CONVENTIONS.md: world frame on the table top (+x away from the
robot, +z up), poses ``a_T_b`` as 4 x 4 float64 arrays mapping b to a. Arrays returned by symgrasp are
read-only views of C++-owned memory (float64 N x 3 points, int32 M x 3 faces, float32 H x W depth);
``np.array(x)`` copies them. Inputs are copied once into C++ values.

Errors: :class:`InputError` (a ValueError) for bad input, with bench's message (what ``bench`` exits
with code 2 on); RuntimeError for anything else.
"""

import json as _json
import os as _os
import shutil as _shutil
import tempfile as _tempfile

from . import _symgrasp
from ._symgrasp import (  # noqa: F401
    Completion,
    Frame,
    Grasp,
    InputError,
    Mesh,
    View,
    build_info,
    execute,
    load_mesh,
    locations,
    methods,
    metrics,
    read_cloud,
    read_depth,
    revolved_mesh,
    set_log_level,
    write_cloud_ply,
)

__version__ = _symgrasp.__version__

__all__ = [
    "Completion", "Frame", "Grasp", "GraspPlan", "InputError", "Mesh", "View", "build_info", "complete", "execute",
    "load_mesh", "locations", "methods", "metrics", "plan_grasps", "read_cloud", "read_depth", "render", "revolved_mesh", "run",
    "set_log_level", "simulate", "write_cloud_ply", "results",
]


def _config_args(config):
    """(file, text) for the C++ side: a YAML path as bench reads it, or a dict as its JSON text."""
    if config is None:
        return None, None
    if isinstance(config, dict):
        return None, _json.dumps(config, indent=1)
    if isinstance(config, (str, _os.PathLike)):
        return _os.fspath(config), None
    raise InputError("config: expected None, a dict of config sections or the path of a YAML file")


def complete(points, viewpoint=(0.0, 0.0, 0.0), table=None, method="superquadric+symmetry", config=None, *,
             normals=None, up=None, seed=1, units="m"):
    """Completes one object's cloud: the call ``bench complete --cloud`` makes, with its defaults.

    points: N x 3 array (float64; copied once), the object's points in the cloud's frame, in `units`
        (m by default; 'auto' picks m, cm or mm from the distance to the viewpoint, as ``--units auto``).
        Or a :class:`View` (``frame.view``), completed as the experiments complete a perceived View.
    viewpoint: the sensor's position in the cloud's frame (``--viewpoint``; a camera-frame cloud: 0, 0, 0).
    table: None (no table constraint: ``bench complete`` without ``--table``), (a, b, c, d) of
        a x + b y + c z + d = 0 in the cloud's frame and units with its normal toward the viewpoint
        (``--table``), or for a View 'view': its perceived table (as every experiment completes).
    method: 'superquadric', 'superquadric+symmetry' (default), 'extrusion' or 'visible-only'.
    config: None, a YAML file or a dict with the sections ``bench complete --config`` reads
        (symmetry, superquadric, extrusion, perception; an experiment's config as it is).
    normals: N x 3 unit normals (optional; estimated from the points otherwise).
    up: the table normal when no table is given (``--up``, default 0, 0, 1).
    seed: seed of the completion's random stream (``--seed``); with the View's digest it keys the
        stream, so the same cloud and seed give bench's numbers to the last bit.

    Returns a :class:`Completion`; a cloud the method cannot complete gives status 'failed' and its
    reason. Raises InputError (bench's message, option names spelled as these arguments) for bad input.
    The GIL is released while it runs.
    """
    config_file, config_text = _config_args(config)
    if isinstance(points, View):
        return _symgrasp._complete_view(points, table, method, config_file, config_text, int(seed))
    if isinstance(table, str):
        raise InputError("table: 'view' is for a View; give None or (a, b, c, d) with points")
    return _symgrasp._complete_points(points, normals, viewpoint, table, method, config_file, config_text, up,
                                      int(seed), units)


def _complete_timed(points, viewpoint=(0.0, 0.0, 0.0), table=None, method="superquadric+symmetry", config=None, *,
                    normals=None, up=None, seed=1, units="m"):
    """complete() on points, returning (Completion, milliseconds spent inside C++) (benchmarks)."""
    config_file, config_text = _config_args(config)
    return _symgrasp._complete_points_timed(points, normals, viewpoint, table, method, config_file, config_text, up,
                                            int(seed), units)


def simulate(mesh, location="C3", yaw_deg=None, clutter=(), camera=None, noise="disparity", seed=1, trial=0, *,
             sensor=None, perception=None):
    """One simulated Kinect v1 frame of `mesh` standing at a table location, perceived.

    The ``simulate`` experiment's kinect trial: the scene (the object, the clutter, the table)
    ray-cast, the sensor effects applied, perception's table, clusters and normals. Its random stream
    is keyed as ``bench run`` keys it: (seed, 'simulate', mesh.name, location, trial, 'sensor'), so
    a config with ``objects: [{name: STEM, mesh: PATH}]`` gives the same frame for the same seed.

    mesh: a :class:`Mesh` in its object frame (load_mesh()); mesh.name is the stream key's object.
    location: a grid cell A1..D5 or a placement P1..P5 (``symgrasp.locations()``).
    yaw_deg: None (the location's yaw, as bench run) or the object's yaw about +z, degrees.
    clutter: [(Mesh, location) or (Mesh, location, yaw_deg), ...] as the config's ``clutter:``.
    camera: None or a dict of the config's ``camera:`` keys (width, height, fx, fy, cx, cy, position,
        look_at, ...). noise: the axial noise model, 'disparity' (default), 'nguyen' or 'none'.
    sensor, perception: dicts of the config's ``sensor:`` and ``perception:`` keys (a 'noise' key in
        `sensor` wins over `noise`). Keys are checked as bench checks a config (InputError).

    Returns a :class:`Frame` (depth, object ids, the object's View; ``frame.view`` None with
    ``frame.reason`` when perception found no cluster on the object). GIL released.
    """
    sensor = dict(sensor or {})
    sensor.setdefault("noise", noise)
    settings = {"sensor": sensor}
    if camera:
        settings["camera"] = dict(camera)
    if perception:
        settings["perception"] = dict(perception)
    return _symgrasp._simulate(mesh, location, None if yaw_deg is None else float(yaw_deg), list(clutter),
                               _json.dumps(settings, indent=1), int(seed), int(trial))


class GraspPlan(list):
    """The grasps planned on a completion (a list of :class:`Grasp`), with what the planner reported.

    best: the eq. 4 manipulability search's result from a random feasible start (a Grasp with
    manipulability, joints_rad, arm_angle_rad), None without a reachable grasp or with search off.
    candidates, seeds: candidates checked and valid seed grasps; rejected: {verdict: count}; plan_ms.
    """

    def __init__(self, grasps, best, info):
        super().__init__(grasps)
        self.best = best
        self.candidates = int(info["candidates"])
        self.seeds = int(info["seeds"])
        self.rejected = dict(info["rejected"])
        self.plan_ms = float(info["plan_ms"])


def plan_grasps(completion, location="C3", clutter=(), *, seed=1, trial=0, arm=True, search=True,
                clutter_margin=0.005):
    """Grasps planned on a completion as Table II plans them (docs/CONVENTIONS.md §12).

    Planning sees what perception saw: the completion's table (z of the plane) and each clutter
    cluster (a :class:`View`, e.g. ``frame.clutter_views``, or N x 3 points) as its world-axis box
    from the table to its top, grown by `clutter_margin` (m). Superquadric completions get the
    superquadric candidates, rotational and linear ones their families (δφ = 5°, δα = 10 mm). With
    `arm`, grasps are IK-filtered for the LWA3; with `search`, the eq. 4 search runs from a random
    feasible start (``plan.best``). The sites are drawn from the stream (seed, 'plan_grasps',
    completion.digest, location, trial, 'grasp'). Returns a :class:`GraspPlan`. GIL released.
    """
    grasps, best, info = _symgrasp._plan_grasps(completion, location, list(clutter), int(seed), int(trial), bool(arm),
                                                bool(search), float(clutter_margin))
    return GraspPlan(grasps, best, info)


def run(config, out=None, threads=None, *, seed=None, report=True, meshes=None):
    """``bench run CONFIG``: runs an experiment and returns its results.json as a dict.

    out: the output folder (``--out``); None runs into a temporary folder removed afterwards (read
    the tables with ``symgrasp.results.load(out)`` for a folder you keep). threads: None (the
    config's ``threads``, as bench without ``-j``), 0 for all cores, or a count. seed: ``--seed``.
    report: False is ``--report off`` (no figures, no index.html). meshes: ``--meshes`` (YCB folder).
    Raises InputError for what bench exits 2 on (the config's errors name file, line and key).
    """
    config = _os.fspath(config)
    temporary = out is None
    folder = _tempfile.mkdtemp(prefix="symgrasp-run-") if temporary else _os.fspath(out)
    try:
        _symgrasp._run(config, folder, threads, seed, bool(report), None if meshes is None else _os.fspath(meshes))
        with open(_os.path.join(folder, "results.json"), encoding="utf-8") as f:
            return _json.load(f)
    finally:
        if temporary:
            _shutil.rmtree(folder, ignore_errors=True)


def render(completion=None, observed=None, truth=None, *, clutter=(), width=800, height=600, table=True,
           focus=None, radius=None, direction=None):
    """A figure as the experiments draw them (OSMesa, offscreen): H x W x 3 uint8 RGB.

    completion: a :class:`Completion` (its mesh in orange, or its points without one); observed:
    N x 3 points or a View (blue); truth: a Mesh in the same frame (translucent green; map it with
    ``mesh.transformed(frame.world_T_object)``); clutter: Meshes (grey). The camera looks at `focus`
    (default: the middle of what is drawn) from `direction` (default behind the table edge, above,
    a little to the robot's left), far enough to see `radius` metres around it.
    """
    meshes, points = [], []
    for m in clutter:
        meshes.append((m, "clutter"))
    if truth is not None:
        meshes.append((truth, "truth"))
    if completion is not None:
        if completion.mesh is not None:
            meshes.append((completion.mesh, "completion"))
        elif len(completion.points):
            points.append((completion.points, "completion"))
    if observed is not None:
        points.append((observed.points if isinstance(observed, View) else observed, "observed"))
    return _symgrasp._render(meshes, points, bool(table), focus, radius, int(width), int(height), direction)


from . import results  # noqa: E402,F401
