"""The same numbers as the bench executable for the same inputs, seed and keys, to the last bit:
`bench complete --cloud` against complete(), `bench run` (experiment simulate) against simulate()
and run(); and the same error messages for the same bad input."""

import numpy as np
import pytest

import symgrasp
from conftest import read_mesh_ply, run_bench

VIEWPOINT = "--viewpoint=-0.15,0,0.75"


def bench_complete(tmp_path, cloud, *args, check=0):
    out = tmp_path / "bench_out"
    code, errors = run_bench("complete", "--cloud", cloud, VIEWPOINT, "--out", out, *args, check=check)
    return out, errors


@pytest.mark.parametrize("method, table, normals", [
    ("superquadric+symmetry", None, False),
    ("superquadric", (0, 0, 1, 0), True),
    ("extrusion", (0, 0, 1, 0), False),
    ("extrusion", None, True),
    ("visible-only", None, False),
])
def test_complete_is_bench_complete_to_the_last_bit(tmp_path, frame, bench_json, method, table, normals):
    view = frame.view
    points, n = np.array(view.points), np.array(view.normals) if normals else None
    cloud = tmp_path / "cloud.ply"
    symgrasp.write_cloud_ply(points, cloud, normals=n, precision="double")
    args = ["--method", method] + (["--table", ",".join(map(str, table))] if table else [])
    out, _ = bench_complete(tmp_path, cloud, *args)
    p = bench_json(out / "parameters.json")
    c = symgrasp.complete(points, (-0.15, 0, 0.75), table=table, method=method, normals=n)
    # The digest hashes every byte of the mesh and the completed cloud (doubles): equal digests,
    # equal completions.
    assert c.digest == p["digest"]
    assert (c.status, c.kind, c.reason) == (p["status"], p["kind"], p["reason"])
    written, _ = symgrasp.read_cloud(out / "completed.ply")  # float32 in the file
    np.testing.assert_array_equal(written, c.points.astype(np.float32).astype(np.float64))
    if c.mesh is not None:
        vertices, faces = read_mesh_ply(out / "mesh.ply")
        np.testing.assert_array_equal(vertices, c.mesh.vertices.astype(np.float32))
        np.testing.assert_array_equal(faces, c.mesh.faces)
    params = c.parameters
    for key in ("method", "kind", "status", "table_constraint", "observed_points", "completed_points"):
        assert params.get(key) == p.get(key), key


def test_seed_and_config_reach_the_same_completion(tmp_path, frame, bench_json):
    view = frame.view
    cloud = tmp_path / "cloud.ply"
    symgrasp.write_cloud_ply(view.points, cloud)
    config = tmp_path / "c.yaml"
    config.write_text("experiment: table1\nsuperquadric:\n  mesh_resolution: 12\nextrusion:\n  pairs: 500\n")
    out, _ = bench_complete(tmp_path, cloud, "--method", "extrusion", "--seed", "7", "--config", config)
    c = symgrasp.complete(view.points, (-0.15, 0, 0.75), method="extrusion", seed=7, config=config)
    assert c.digest == bench_json(out / "parameters.json")["digest"]
    other_seed = symgrasp.complete(view.points, (-0.15, 0, 0.75), method="extrusion", seed=8, config=config)
    assert other_seed.digest != c.digest or other_seed.kind == c.kind  # keyed by the seed (may coincide)


def test_a_failed_completion_is_bench_exit_4_with_the_same_reason(tmp_path, bench_json):
    points = np.array([[0.3, 0.0, 0.0], [0.31, 0.0, 0.01], [0.3, 0.01, 0.02], [0.32, 0.01, 0.0], [0.3, 0.02, 0.01]])
    cloud = tmp_path / "few.ply"
    symgrasp.write_cloud_ply(points, cloud)
    out, _ = bench_complete(tmp_path, cloud, "--method", "extrusion", check=4)
    c = symgrasp.complete(points, (-0.15, 0, 0.75), method="extrusion")
    p = bench_json(out / "parameters.json")
    assert c.status == p["status"] == "failed" and c.reason == p["reason"] != ""


def test_bad_input_has_benchs_message(tmp_path, frame):
    view = frame.view
    cloud = tmp_path / "cloud.ply"
    symgrasp.write_cloud_ply(view.points, cloud)
    # A config error: the same file, the same message (file:line:column, dotted key).
    config = tmp_path / "bad.yaml"
    config.write_text("superquadric:\n  eps_min: many\n")
    _, errors = bench_complete(tmp_path, cloud, "--config", config, check=2)
    with pytest.raises(symgrasp.InputError) as e:
        symgrasp.complete(view.points, (-0.15, 0, 0.75), config=config)
    assert str(e.value) == errors[-1]
    # A table facing away: bench names its option --table, Python its argument table.
    _, errors = bench_complete(tmp_path, cloud, "--table", "0,0,-1,0", check=2)
    with pytest.raises(symgrasp.InputError) as e:
        symgrasp.complete(view.points, (-0.15, 0, 0.75), table=(0, 0, -1, 0))
    assert str(e.value) == errors[-1].replace("--table", "table", 1)
    # An unknown method.
    _, errors = bench_complete(tmp_path, cloud, "--method", "nonsense", check=2)
    with pytest.raises(symgrasp.InputError) as e:
        symgrasp.complete(view.points, (-0.15, 0, 0.75), method="nonsense")
    assert str(e.value) == errors[-1].replace("--method", "method", 1)
    # NaN in the cloud: the same reader (io::parse_cloud), naming "points" instead of the file.
    bad = np.array(view.points)
    bad[3, 1] = np.nan
    nan_cloud = tmp_path / "nan.ply"
    symgrasp.write_cloud_ply(np.nan_to_num(bad), nan_cloud)
    raw = bytearray(nan_cloud.read_bytes())
    header = raw.index(b"end_header\n") + len(b"end_header\n")
    raw[header + (3 * 3 + 1) * 8: header + (3 * 3 + 2) * 8] = np.array([np.nan]).tobytes()
    nan_cloud.write_bytes(bytes(raw))
    _, errors = bench_complete(tmp_path, nan_cloud, check=2)
    with pytest.raises(symgrasp.InputError) as e:
        symgrasp.complete(bad, (-0.15, 0, 0.75))
    assert str(e.value) == errors[-1].replace(str(nan_cloud), "points")
    # A malformed mesh file, as bench grasp reports it (the same pre-check, naming file and line).
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 9\n")
    _, errors = run_bench("grasp", "--mesh", broken, "--out", tmp_path / "g", check=2)
    with pytest.raises(symgrasp.InputError) as e:
        symgrasp.load_mesh(broken)
    assert str(e.value) == errors[-1] and "broken.obj" in errors[-1]


def simulate_config(tmp_path, can_path, seed=3):
    config = tmp_path / "sim.yaml"
    config.write_text(
        "experiment: simulate\n"
        f"objects: [{{name: can, mesh: {can_path}, units: m}}]\n"
        "locations: [B4, P2]\n"
        f"seed: {seed}\ntrials: 2\n"
        "outputs: {figures: false, clouds: true}\n")
    return config


def test_simulate_is_bench_run_simulate_to_the_last_bit(tmp_path, can, can_path):
    config = simulate_config(tmp_path, can_path)
    out = tmp_path / "bench_run"
    run_bench("run", "--config", config, "--out", out, "--report", "off", check=0)
    tables = symgrasp.results.load(out)
    rows = tables["simulate"]
    assert len(rows) == 4 and (rows["status"] == "ok").all()
    for _, row in rows.iterrows():
        f = symgrasp.simulate(can, row["location"], seed=3, trial=int(row["trial"]))
        assert f.view is not None, f.reason
        assert f.valid_pixels == row["valid_pixels"] and len(f.view) == row["object_points"]
        assert f.hole_pixels == row["hole_pixels"] and f.shadowed_pixels == row["shadowed_pixels"]
        written, normals = symgrasp.read_cloud(out / "clouds" / f"can_{row['location']}_t{int(row['trial'])}.ply")
        np.testing.assert_array_equal(written, f.view.points.astype(np.float32).astype(np.float64))
        # Normals as float32 in the file; the reader makes them unit again (exactly as here).
        n32 = f.view.normals.astype(np.float32).astype(np.float64)
        norm = np.sqrt(n32[:, 0] ** 2 + n32[:, 1] ** 2 + n32[:, 2] ** 2)
        n32 = np.where(np.abs(norm - 1.0)[:, None] > 1e-12, n32 / norm[:, None], n32)
        np.testing.assert_array_equal(normals, n32)
    # P2 stands at yaw 30 deg: yaw_deg=None keeps the location's yaw, as bench run does.
    p2 = symgrasp.simulate(can, "P2", seed=3)
    np.testing.assert_allclose(p2.world_T_object[:2, 0], [np.cos(np.pi / 6), np.sin(np.pi / 6)], atol=1e-12)


def test_run_is_bench_run(tmp_path, can_path):
    config = simulate_config(tmp_path, can_path)
    out = tmp_path / "python_run"
    doc = symgrasp.run(config, out=out, threads=1, report=False)
    run_bench("run", "--config", config, "--out", tmp_path / "bench_run", "--report", "off", check=0)
    mine, theirs = symgrasp.results.load(out), symgrasp.results.load(tmp_path / "bench_run")
    timing = ["sim_ms", "perception_ms"]
    assert mine["simulate"].drop(columns=timing).equals(theirs["simulate"].drop(columns=timing))
    assert doc["counts"] == {"trials": 4, "ok": 4, "suspect": 0, "failed": 0, "skipped": 0}
    assert doc["run"]["experiment"] == "simulate" and doc["run"]["threads"] == 1
    s = mine["summaries"]
    assert set(s.columns) == {"key", "group", "metric", "stat", "value", "count"}
    assert s.set_index("key").loc["all/failed_trials/value", "value"] == 0
    assert len(mine["records"]) == 4 and "object_points" in mine["records"]
    # out=None: a temporary folder, gone afterwards; the results come back all the same.
    again = symgrasp.run(config, report=False)
    assert again["counts"] == doc["counts"]


def test_run_errors_are_benchs(tmp_path):
    config = tmp_path / "bad.yaml"
    config.write_text("experiment: simulate\nseed: many\n")
    _, errors = run_bench("run", "--config", config, "--out", tmp_path / "b", check=2)
    with pytest.raises(symgrasp.InputError) as e:
        symgrasp.run(config, out=tmp_path / "p")
    assert str(e.value) == errors[-1]
