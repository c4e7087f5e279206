"""Renderer hard cases: objects around the camera, crossing the near plane, behind it, shrunk to
a point; extreme output sizes; every device profile in emulate mode.

Contract: a frame of the requested size every time (emulate mode records what a device could
not do as warnings instead of failing), the plan skips what cannot be seen, and the background
survives wherever no object covers it.
"""

from __future__ import annotations

import functools

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_frame
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.render import Renderer
from andar_py.scene import Scene
from andar_py.tracking import MarkerSpec, Pattern, Tracker


@functools.cache
def _tracked():
    f = default_frame()
    cam = CameraParams.load(data_path("camera_para.dat"))
    spec = MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), 80.0)
    result = Tracker(cam, [spec]).process(f.image)
    assert result.get("hiro") is not None
    return f.image, result


def _camera_in_marker_frame(result) -> tuple[np.ndarray, np.ndarray]:
    """The camera centre and its viewing direction, in the marker frame (mm)."""
    m = result.get("hiro")
    R, t = np.asarray(m.rotation), np.asarray(m.translation)
    return -R.T @ t, R.T @ np.array([0.0, 0.0, 1.0])


def _obj(name, translate, mesh, material):
    return {
        "name": name,
        "marker": "hiro",
        "mesh": mesh,
        "transform": {"translate": [float(v) for v in translate]},
        "material": material,
    }


def _scene(case: str, result) -> Scene:
    eye, fwd = _camera_in_marker_frame(result)
    glass = {"type": "refraction", "eta": 1.5, "fresnel": True}
    mirror = {"type": "reflection", "fresnel": True}
    objects = {
        # the eye inside a 3 m glass ball: it covers the screen and crosses the near plane
        "around_camera": [_obj("ball", eye, {"primitive": "sphere", "radius": 3000.0}, glass)],
        # a box whose centre sits 20 mm in front of the eye: the near plane (50 mm) cuts it
        "crossing_near_plane": [
            _obj("box", eye + 20.0 * fwd, {"primitive": "cube", "size": 120.0}, mirror)
        ],
        # entirely behind the eye
        "behind_camera": [_obj("ball", eye - 300.0 * fwd, {"primitive": "sphere"}, glass)],
        # shrunk to (nearly) a point on the marker
        "point_sized": [
            _obj("dot", (0, 0, 0), {"primitive": "sphere", "radius": 1e-3}, mirror),
            _obj("dot2", (10, 0, 0), {"primitive": "cube", "size": 1e-3}, glass),
        ],
        # far beyond the far plane
        "beyond_far_plane": [_obj("ball", eye + 1e5 * fwd, {"primitive": "sphere"}, mirror)],
    }[case]
    return Scene.from_dict({"render": {"cube_face": 64}, "objects": objects})


CASES = ["around_camera", "crossing_near_plane", "behind_camera", "point_sized", "beyond_far_plane"]


@pytest.fixture(scope="module")
def renderers(gl_context):
    """One renderer per (device, size), reused across cases, all on the checked session context
    (so the ``gl`` fixture's error checks see every call)."""
    made: dict[tuple[str, tuple[int, int]], Renderer] = {}

    def get(device: str, size: tuple[int, int]) -> Renderer:
        key = (device, size)
        if key not in made:
            made[key] = Renderer(device, size, ctx=gl_context)
        return made[key]

    yield get
    for r in made.values():
        close = getattr(r, "close", None)
        if close is not None:
            close()


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("device", ["desktop", "droid", "xoom"])
def test_hard_object_placements_render_a_full_frame(case, device, renderers):
    image, result = _tracked()
    size = (320, 240)
    out = renderers(device, size).render(_scene(case, result), cv2.resize(image, size), result)
    assert out.image.shape == (240, 320, 3) and out.image.dtype == np.uint8
    if case in ("behind_camera", "beyond_far_plane"):
        # nothing visible: the plan draws only the background
        programs = {getattr(e, "program", None) for e in out.trace} - {None}
        assert programs <= {"background", "background+CAMERA_YUV"}, programs
    if case == "point_sized":
        # a point-sized object leaves the camera frame all but untouched
        diff = np.abs(out.image.astype(int) - cv2.resize(image, size).astype(int))
        assert np.mean(diff.max(axis=2) > 24) < 0.01


@pytest.mark.parametrize("size", [(2, 2), (4096, 2), (2, 2048), (8192, 8)])
def test_extreme_output_sizes_render_every_material(size, renderers):
    image, result = _tracked()
    scene = Scene.from_dict(
        {
            "render": {"cube_face": 16},
            "objects": [
                _obj(
                    "a", (0, 0, 30), {"primitive": "sphere", "radius": 30}, {"type": "reflection"}
                ),
                _obj("b", (0, 0, 90), {"primitive": "cube", "size": 40}, {"type": "refraction"}),
                _obj("c", (0, 0, 140), {"primitive": "torus"}, {"type": "diffuse"}),
            ],
        }
    )
    out = renderers("desktop", size).render(scene, cv2.resize(image, size), result)
    assert out.image.shape == (size[1], size[0], 3)
