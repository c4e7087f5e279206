"""SSBB pass: approximate (AABB corners) contains exact (triangles), near plane and behind."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.geometry import modelview_from_pose
from andar_py.scene import Scene, SsbbMode, cube, plane, sphere, torus
from andar_py.scene.scene import euler_matrix

from .helpers import FACING, camera

SIZE = (320, 240)
CAM = camera(SIZE)
PROJ = CAM.gl_projection(viewport_exact=True)
MESHES = {
    "sphere": sphere(30, 16, 8),
    "cube": cube(40),
    "torus": torus(30, 8, 16, 8),
    "plane": plane(60, 40),
}


def _object(mesh_name: str):
    s = Scene.from_dict(
        {
            "objects": [
                {"name": "o", "mesh": {"primitive": "cube"}, "material": {"type": "reflection"}}
            ]
        }
    )
    o = s.objects[0]
    import dataclasses

    return dataclasses.replace(o, mesh=MESHES[mesh_name])


def _boxes(mesh_name, rot, t):
    from andar_py.render.passes.ssbb import object_ssbb

    obj = _object(mesh_name)
    mv = modelview_from_pose(rot, t)
    return (
        object_ssbb(obj, mv, PROJ, SIZE, SsbbMode.APPROXIMATE),
        object_ssbb(obj, mv, PROJ, SIZE, SsbbMode.EXACT),
    )


@given(
    mesh=st.sampled_from(sorted(MESHES)),
    # Rounded: denormal angles would only test numpy's underflow flag.
    angles=st.tuples(*[st.floats(-180, 180).map(lambda a: round(a, 4))] * 3),
    x=st.floats(-400, 400),
    y=st.floats(-300, 300),
    z=st.floats(-300, 1500),
)
def test_approximate_ssbb_contains_the_exact_one(mesh, angles, x, y, z):
    rot = FACING @ euler_matrix(angles)
    approx, exact = _boxes(mesh, rot, np.array([x, y, z]))
    if exact is not None:
        assert approx is not None and approx.contains(exact, tol=1e-6)
    for box in (approx, exact):
        if box is not None:
            assert np.all(np.isfinite([box.x0, box.y0, box.x1, box.y1]))
            assert -0.5 <= box.x0 <= box.x1 <= SIZE[0] - 0.5
            assert -0.5 <= box.y0 <= box.y1 <= SIZE[1] - 0.5


def test_an_object_behind_the_camera_has_no_ssbb():
    approx, exact = _boxes("sphere", FACING, np.array([0.0, 0.0, -200.0]))
    assert approx is None and exact is None


def test_an_object_crossing_the_near_plane_gets_its_visible_extent():
    # Centre 30 mm in front of the eye, radius 30: the near plane (50 mm) cuts through it.
    approx, exact = _boxes("sphere", FACING, np.array([0.0, 0.0, 60.0]))
    assert approx is not None and exact is not None
    assert (approx.width, approx.height) == pytest.approx(SIZE)  # the whole image
    assert approx.contains(exact)


def test_a_rotated_sphere_shows_why_the_paper_called_the_box_approximate():
    rot = FACING @ euler_matrix((0, 45, 45))
    approx, exact = _boxes("sphere", rot, np.array([0.0, 0.0, 400.0]))
    assert approx.area > 1.5 * exact.area
