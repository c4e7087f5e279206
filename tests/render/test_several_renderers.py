"""Several Renderers, each with its own standalone GL context, used in turns."""

from __future__ import annotations

import numpy as np

from andar_py.render import Renderer
from andar_py.scene import Scene

from .helpers import SIZE, facing_pose, gradient_image, sphere_scene, tracking

HIRO = tracking(("hiro", *facing_pose(220, tilt=25)))  # the sphere fills ~1/3 of the frame


def test_interleaved_renderers_each_draw_into_their_own_context():
    scene = Scene.from_dict(sphere_scene({"type": "reflection"}, render={"cube_face": 64}))
    img = gradient_image()
    first = Renderer(device="droid", size=SIZE)
    try:
        alone = first.render(scene, img, HIRO)
        # A second context is created (and made current) between two frames of the first.
        second = Renderer(device="xoom", size=SIZE)
        try:
            other = second.render(scene, img, HIRO)
            again = first.render(scene, img, HIRO)
        finally:
            second.close()
        after_close = first.render(scene, img, HIRO)
    finally:
        first.close()
    assert alone.stats["fragments"] == again.stats["fragments"] == after_close.stats["fragments"]
    assert "reflection[ball]" in alone.stats["passes"]
    assert other.stats["fragments"] > SIZE[0] * SIZE[1]
    assert np.array_equal(alone.image, again.image)
    assert np.array_equal(alone.image, after_close.image)
