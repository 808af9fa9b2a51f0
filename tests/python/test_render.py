"""The figures' renderer (OSMesa) from Python, and after `import open3d` where Open3D is installed:
its GL libraries must not shadow OSMesa's (docs/BUILDING.md, pitfall 4: a black image)."""

import subprocess
import sys

import numpy as np
import pytest

import symgrasp

ORANGE = np.array([0.95, 0.55, 0.15]) * 255  # the completion's colour (app/figures.hpp)


def check_figure(image):
    assert image.dtype == np.uint8 and image.shape == (240, 320, 3)
    assert image.std() > 5, "a uniform image: nothing was drawn"
    assert (image.reshape(-1, 3) > 0).any(axis=1).mean() > 0.5, "mostly black: OSMesa did not render"
    # Some pixels carry the completion's orange (blended with the table or the truth behind it).
    reddish = (image[..., 0].astype(int) - image[..., 2].astype(int)) > 60
    assert reddish.sum() > 100


def test_render_a_completion(can, frame):
    c = symgrasp.complete(frame.view, table="view", method="extrusion")
    image = symgrasp.render(c, frame.view, can.transformed(frame.world_T_object), width=320, height=240)
    check_figure(image)
    again = symgrasp.render(c, frame.view, can.transformed(frame.world_T_object), width=320, height=240)
    np.testing.assert_array_equal(image, again)  # deterministic


SCRIPT = r"""
import sys
import open3d  # first: its libraries load before symgrasp's
import symgrasp
sys.path.insert(0, {tests!r})
from conftest import write_cylinder_obj
from test_render import check_figure
can = symgrasp.load_mesh(write_cylinder_obj({path!r}), units="m")
frame = symgrasp.simulate(can, "C3")
c = symgrasp.complete(frame.view, table="view", method="extrusion")
check_figure(symgrasp.render(c, frame.view, width=320, height=240))
print("rendered after open3d", open3d.__version__)
"""


def test_render_after_importing_open3d(tmp_path):
    probe = subprocess.run([sys.executable, "-c", "import open3d"], capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip("open3d is not importable by " + sys.executable + ": the check that its GL libraries do not "
                    "shadow OSMesa's needs it (pip or apt python3-open3d)")
    import os
    script = SCRIPT.format(tests=os.path.dirname(__file__), path=str(tmp_path / "can.obj"))
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr


def test_render_with_the_system_libgl_loaded_first(tmp_path):
    """What Open3D (or matplotlib's GL backends) would do: the system libGL loaded, globally, first."""
    import ctypes.util
    import os
    libgl = ctypes.util.find_library("GL")
    if not libgl:
        pytest.skip("no system libGL to load first")
    script = SCRIPT.replace("import open3d  # first: its libraries load before symgrasp's",
                            f"import ctypes; ctypes.CDLL({libgl!r}, mode=ctypes.RTLD_GLOBAL)")
    script = script.replace('print("rendered after open3d", open3d.__version__)', 'print("rendered")')
    script = script.format(tests=os.path.dirname(__file__), path=str(tmp_path / "can.obj"))
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
