"""The symgrasp module's API: shapes, dtypes and frames of what it returns, zero-copy outputs, errors,
the GIL, metrics, grasps. Comparisons with the bench executable are in test_bench_parity.py."""

import gc
import threading
import time

import numpy as np
import pytest

import symgrasp
from conftest import shared_meshes


def c_buffer(a):
    return a.__array_interface__["data"][0]


# --- meshes -------------------------------------------------------------------------------------

def test_load_mesh_normalizes_into_the_object_frame(can):
    v, f = can.vertices, can.faces
    assert v.dtype == np.float64 and v.shape == (98, 3) and v.flags.c_contiguous
    assert f.dtype == np.int32 and f.shape == (192, 3) and f.flags.c_contiguous
    assert v[:, 2].min() == 0.0  # resting on z = 0
    lo, hi = can.bounds
    np.testing.assert_allclose((lo + hi)[:2] / 2, 0.0, atol=1e-12)  # centred in x-y
    assert can.name == "file/can" and can.units == "m" and can.scale == 1.0
    assert can.volume_m3 == pytest.approx(np.pi * 0.03**2 * 0.12, rel=0.01)


def test_mesh_from_arrays_is_copied_once_and_validated():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64) * 0.1
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    m = symgrasp.Mesh(v, f, name="file/tet")
    v[0, 0] = 5.0  # the mesh holds its own copy
    assert m.vertices[0, 0] == 0.0
    assert m.volume_m3 == pytest.approx(1e-3 / 6)
    with pytest.raises(symgrasp.InputError, match="faces: face 0 indexes vertex 9 of 4"):
        symgrasp.Mesh(v, [[0, 1, 9]])
    with pytest.raises(symgrasp.InputError, match=r"vertices: expected an N x 3 array, found shape \(4, 2\)"):
        symgrasp.Mesh(v[:, :2], f)


# --- zero copy ----------------------------------------------------------------------------------

def test_outputs_are_views_of_the_cpp_buffers(can, frame):
    a, b = can.vertices, can.vertices
    assert c_buffer(a) == c_buffer(b) == can._vertices_address
    assert np.shares_memory(a, b)
    assert c_buffer(can.faces) == can._faces_address
    view = frame.view
    assert c_buffer(view.points) == view._points_address
    assert c_buffer(frame.depth) == frame._depth_address
    assert frame.depth.dtype == np.float32 and frame.depth.shape == (480, 640)
    assert frame.object_id.dtype == np.int32 and frame.object_id.shape == (480, 640)
    c = symgrasp.complete(view, table="view", method="extrusion")
    assert c_buffer(c.points) == c._points_address and np.shares_memory(c.points, c.points)
    assert c_buffer(c.mesh.vertices) == c._mesh_vertices_address
    assert c.mesh.faces.dtype == np.int32 and c.mesh.vertices.dtype == np.float64
    for array in (a, view.points, frame.depth, c.points, c.mesh.faces):
        assert not array.flags.writeable  # read-only: the C++ objects stay what the pipeline made
        with pytest.raises(ValueError):
            array[0] = 0


def test_an_array_keeps_its_owner_alive(frame):
    c = symgrasp.complete(frame.view, table="view", method="extrusion")
    points, vertices = c.points, c.mesh.vertices
    copies = points.copy(), vertices.copy()
    del c
    gc.collect()
    for _ in range(50):  # churn the allocator: freed memory would be reused and overwritten
        symgrasp.complete(frame.view, table="view", method="superquadric")
    np.testing.assert_array_equal(points, copies[0])
    np.testing.assert_array_equal(vertices, copies[1])


# --- simulate -----------------------------------------------------------------------------------

def test_simulate_returns_the_frame_and_the_object_view(can, frame):
    view = frame.view
    n = len(view)
    assert n > 500 and view.points.shape == (n, 3) and view.normals.shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(view.normals, axis=1), 1.0, atol=1e-9)
    # World frame: the can stands at C3 = (0.35, 0); the camera at (-0.15, 0, 0.75).
    np.testing.assert_allclose(frame.world_T_object[:3, 3], [0.35, 0.0, 0.0])
    np.testing.assert_allclose(view.viewpoint, [-0.15, 0.0, 0.75])
    assert np.abs(view.points[:, :2].mean(axis=0) - [0.35, 0.0]).max() < 0.04
    assert 0.0 < view.points[:, 2].min() and view.points[:, 2].max() < 0.125
    a, b, c, d = view.table
    assert c > 0.99 and abs(d) < 0.005  # the perceived table: z = 0, normal up
    # Depth: metres along the optical axis, 0 = no return; the object's pixels are id 1.
    assert 0.5 < frame.depth[frame.depth > 0].min() and frame.depth.max() < 4.0
    assert frame.object_pixels == int((frame.object_id == 1).sum()) > 0
    assert view.has_image and view.mask.shape == (480, 640) and view.mask.dtype == np.uint8


def test_simulate_is_deterministic_and_keyed_by_seed_and_trial(can, frame):
    again = symgrasp.simulate(can, "C3", seed=1)
    np.testing.assert_array_equal(again.depth, frame.depth)
    assert again.view.digest == frame.view.digest
    other = symgrasp.simulate(can, "C3", seed=1, trial=1)
    assert not np.array_equal(other.depth, frame.depth)
    clean = symgrasp.simulate(can, "C3", noise="none", sensor={"holes": False})
    assert clean.view.digest != frame.view.digest


def test_simulate_with_clutter_reports_the_other_clusters(can):
    f = symgrasp.simulate(can, "C3", clutter=[(can, "C4")])
    assert f.view is not None and len(f.clutter_views) == 1
    assert (f.object_id == 2).any()  # the clutter's pixels
    assert f.clutter_views[0].points[:, 1].mean() == pytest.approx(-0.10, abs=0.03)  # C4: y = -0.10


def test_simulate_rejects_bad_settings_as_bench_does(can):
    with pytest.raises(symgrasp.InputError, match="key 'sensor.noise'"):
        symgrasp.simulate(can, noise="loud")
    with pytest.raises(symgrasp.InputError, match="camera.nonsense"):
        symgrasp.simulate(can, camera={"nonsense": 1})
    with pytest.raises(symgrasp.InputError, match="Z9"):
        symgrasp.simulate(can, "Z9")


# --- complete -----------------------------------------------------------------------------------

def test_complete_points_gives_a_completion_in_the_clouds_frame(frame):
    view = frame.view
    c = symgrasp.complete(view.points, view.viewpoint, table=view.table, method="extrusion")
    assert c.status in ("ok", "suspect") and c.kind == "rotational" and c.completed
    assert c.table_known and c.method == "extrusion"
    assert c.parameters["kind"] == "rotational" and c.parameters["digest"] == c.digest
    assert set(c.timings) == {"symmetry_ms", "fit_ms", "analysis_ms", "mesh_ms", "total_ms"}
    assert c.timings["total_ms"] > 0
    assert c.family["kind"] == "rotational"
    assert abs(c.family["axis_direction"][2]) > 0.99  # the can's axis: vertical
    lo, hi = c.mesh.bounds
    assert lo[2] > -0.006  # nothing completed below the known table


def test_complete_without_table_applies_no_table_constraint(frame):
    c = symgrasp.complete(frame.view.points, frame.view.viewpoint, method="superquadric")
    assert not c.table_known and c.completed


def test_a_cloud_the_method_cannot_complete_is_a_failed_completion():
    points = np.array([[0.3, 0.0, 0.0], [0.31, 0.0, 0.01], [0.3, 0.01, 0.02], [0.32, 0.01, 0.0], [0.3, 0.02, 0.01]])
    c = symgrasp.complete(points, (-0.15, 0, 0.75), method="extrusion")
    assert c.status == "failed" and c.reason and c.mesh is None and not c.completed


def test_config_as_dict_or_yaml_file_is_the_same(frame, tmp_path):
    view = frame.view
    path = tmp_path / "c.yaml"
    path.write_text("superquadric:\n  mesh_resolution: 16\n")
    a = symgrasp.complete(view.points, view.viewpoint, view.table, config={"superquadric": {"mesh_resolution": 16}})
    b = symgrasp.complete(view.points, view.viewpoint, view.table, config=path)
    d = symgrasp.complete(view.points, view.viewpoint, view.table)
    assert a.digest == b.digest != d.digest


def test_bad_input_raises_input_error_a_value_error(frame):
    view = frame.view
    assert issubclass(symgrasp.InputError, ValueError)
    with pytest.raises(symgrasp.InputError, match="method 'nonsense' is not one of: superquadric"):
        symgrasp.complete(view.points, view.viewpoint, method="nonsense")
    with pytest.raises(symgrasp.InputError, match=r"points: expected an N x 3 array, found shape \(5,\)"):
        symgrasp.complete(np.zeros(5), view.viewpoint)
    with pytest.raises(symgrasp.InputError, match="table: the normal .* points away from the viewpoint"):
        symgrasp.complete(view.points, view.viewpoint, table=(0, 0, -1, 0))
    with pytest.raises(symgrasp.InputError, match="key 'superquadric.nonsense'"):
        symgrasp.complete(view.points, view.viewpoint, config={"superquadric": {"nonsense": 1}})
    with pytest.raises(symgrasp.InputError, match="cloud file not found|not found"):
        symgrasp.read_cloud("/nonexistent/cloud.ply")


def test_other_errors_raise_runtime_error():
    flat = symgrasp.Mesh([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0]], [[0, 1, 2]])  # every face of zero area
    with pytest.raises(RuntimeError) as e:
        symgrasp.metrics(np.array([[0.0, 0.0, 0.0]]), flat)
    assert not isinstance(e.value, ValueError) and "zero area" in str(e.value)


def test_the_gil_is_released_while_completing(frame):
    view = frame.view
    done = threading.Event()
    ticks = 0

    def work():
        for _ in range(5):
            symgrasp.complete(view.points, view.viewpoint, view.table, method="superquadric+symmetry")
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    elapsed = time.perf_counter() - start
    # With the GIL held for the whole of each call, this loop could barely run while it lasted.
    assert elapsed > 0.02 and ticks > 1000, (ticks, elapsed)


# --- metrics ------------------------------------------------------------------------------------

def test_metrics_units_and_conventions(can):
    rng = np.random.default_rng(0)
    a = rng.uniform(0, 2 * np.pi, 5000)
    z = rng.uniform(0.005, 0.115, 5000)
    r = 0.03 * np.cos(np.pi / 48)  # the facets' apothem: on the faceted can's side
    on = np.column_stack([r * np.cos(a), r * np.sin(a), z])
    out = np.column_stack([(r + 0.001) * np.cos(a), (r + 0.001) * np.sin(a), z])
    m0 = symgrasp.metrics(on, can)
    m1 = symgrasp.metrics(out, can)
    assert m0["accuracy_mm"] < 0.05
    assert m1["accuracy_mm"] == pytest.approx(1.0, abs=0.05)  # 1 mm outside the side wall
    for m in (m0, m1):
        assert m["chamfer_l1_sum_mm"] == pytest.approx(2 * m["chamfer_l1_halfsum_mm"])
        assert m["chamfer_l1_sum_mm"] == pytest.approx(m["accuracy_mm"] + m["completeness_mm"])
        assert 0 <= m["fscore_5mm"] <= 1 and m["hausdorff_mm"] >= m["accuracy_mm"]
    assert m1["fscore_2mm"] < m1["fscore_5mm"]
    assert symgrasp.metrics(out, can) == m1  # the same stream: the same numbers
    # The truth placed by a pose: the same points moved with it give the same accuracy.
    T = np.eye(4)
    T[:3, 3] = [0.35, 0.0, 0.0]
    m2 = symgrasp.metrics(out + [0.35, 0.0, 0.0], can, world_T_object=T)
    assert m2["accuracy_mm"] == pytest.approx(m1["accuracy_mm"], abs=1e-9)


def test_metrics_of_a_simulated_completion(can, frame):
    c = symgrasp.complete(frame.view, table="view", method="extrusion")
    m = symgrasp.metrics(c, can, frame.world_T_object)
    assert m["points"] == len(c.points)
    assert m["accuracy_mm"] < 3.0 and m["completeness_mm"] < 3.0  # the paper's ~2 mm on a can
    failed = symgrasp.complete(np.array([[0.3, 0, 0], [0.31, 0, 0.01], [0.3, 0.01, 0.02], [0.32, 0.01, 0]]),
                               (-0.15, 0, 0.75), method="extrusion")
    with pytest.raises(symgrasp.InputError, match="the completion has no points"):
        symgrasp.metrics(failed, can)


def test_a_ycb_can_from_the_shared_meshes():
    folder = shared_meshes()
    path = folder / "ycb" / "005_tomato_soup_can" / "textured.obj"
    if not path.exists():
        pytest.skip(f"{path} is absent")
    mesh = symgrasp.load_mesh(path, name="ycb/005_tomato_soup_can")
    f = symgrasp.simulate(mesh, "C3")
    c = symgrasp.complete(f.view, table="view", method="extrusion")
    assert c.kind == "rotational"
    assert symgrasp.metrics(c, mesh, f.world_T_object)["accuracy_mm"] < 5.0


# --- grasps -------------------------------------------------------------------------------------

def test_plan_grasps_and_execute(can):
    f = symgrasp.simulate(can, "C3", clutter=[(can, "C4")])
    c = symgrasp.complete(f.view, table="view", method="extrusion")
    plan = symgrasp.plan_grasps(c, "C3", clutter=f.clutter_views)
    assert len(plan) > 0 and plan.candidates >= len(plan) and plan.seeds > 0
    g = plan[0]
    assert g.pose.shape == (4, 4)
    R = g.pose[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-9)
    np.testing.assert_allclose(g.pose[:3, 2], g.approach, atol=1e-12)  # z = approach
    np.testing.assert_allclose(g.pose[:3, 1], g.closing, atol=1e-12)   # y = closing
    assert 0 < g.width_m <= g.opening_m <= 0.070
    assert g.family >= 0
    # The IK filter accepted every planned grasp on the search's δψ lattice, so each has an arm
    # configuration there; its manipulability is the best of them.
    assert all(p.manipulability > 0 and p.joints_rad.shape == (7,) for p in list(plan)[:5])
    assert symgrasp.plan_grasps(c, "C3", clutter=f.clutter_views, arm=False, search=False)[0].manipulability is None
    best = plan.best
    assert best is not None and best.manipulability >= best.manipulability_initial > 0
    assert best.joints_rad.shape == (7,)
    again = symgrasp.plan_grasps(c, "C3", clutter=f.clutter_views)
    assert len(again) == len(plan) and np.array_equal(again[0].pose, plan[0].pose)
    at_c4 = np.eye(4)
    at_c4[:3, 3] = [0.35, -0.10, 0.0]  # the clutter can, where it stands
    clutter = [(can, at_c4)]
    judged = symgrasp.execute(best, can, f.world_T_object, judge="all", clutter=clutter)
    assert set(judged) == {"physics", "geometric", "force-closure"}
    for j in judged.values():
        assert isinstance(j["success"], bool) and (j["success"] or j["failure"])
    # Grasps planned on a can's completion, executed on the can without calibration error: most hold.
    geometric = [symgrasp.execute(g, can, f.world_T_object, judge="geometric", clutter=clutter)["geometric"]
                 for g in plan[:10]]
    assert sum(j["success"] for j in geometric) >= 5, geometric
    with pytest.raises(symgrasp.InputError, match="judge 'magic' is not one of"):
        symgrasp.execute(best, can, f.world_T_object, judge="magic")


def test_plan_grasps_needs_a_mesh(frame):
    c = symgrasp.complete(frame.view, table="view", method="visible-only")
    with pytest.raises(symgrasp.InputError, match="the completion has no mesh"):
        symgrasp.plan_grasps(c, "C3")


def test_load_mesh_imports_gltf_in_the_isolated_helper(tmp_path):
    """A format without our pre-check goes to the symgrasp-import helper process (found from
    Python too), and glTF's Y-up becomes +z."""
    import base64
    import json
    v = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0, -0.1], [0, 0.05, 0]], dtype="<f4")  # glTF: y up
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype="<u2")
    blob = v.tobytes() + f.tobytes()
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": v.nbytes},
                        {"buffer": 0, "byteOffset": v.nbytes, "byteLength": f.nbytes}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                       "min": v.min(axis=0).tolist(), "max": v.max(axis=0).tolist()},
                      {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}],
    }
    path = tmp_path / "tet.gltf"
    path.write_text(json.dumps(doc))
    m = symgrasp.load_mesh(path, units="m")
    assert m.name == "file/tet" and len(m) == 4
    lo, hi = m.bounds
    np.testing.assert_allclose(hi - lo, [0.1, 0.1, 0.05], atol=1e-6)  # y (0.05 tall) is now z


def test_revolved_mesh_is_the_profile_turned_about_z():
    can = symgrasp.revolved_mesh([(0, 0), (0.03, 0), (0.03, 0.12), (0, 0.12)], 48, name="test/can")
    v = can.vertices
    r = np.hypot(v[:, 0], v[:, 1])
    assert v[:, 2].min() == 0 and abs(v[:, 2].max() - 0.12) < 1e-15  # resting on z = 0
    assert np.all((np.abs(r - 0.03) < 1e-12) | (r < 1e-12))          # on the wall or a pole
    with pytest.raises(symgrasp.InputError):
        symgrasp.revolved_mesh([(0, 0), (0.03, 0)])
