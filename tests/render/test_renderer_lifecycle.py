"""Renderer's lifecycle and argument checks: close is idempotent, rendering after it is a
clear RenderError, and wrong arguments are ConfigErrors naming the argument and the value,
raised before any GL work (a failing EGL setup is one line from the CLI)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from andar_py.errors import ConfigError, RenderError
from andar_py.render import Renderer
from andar_py.scene import Scene

from .helpers import SIZE, Pose, camera, facing_pose, gradient_image, sphere_scene, tracking

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def own_renderer(gl_context):
    made: list[Renderer] = []

    def make(**kwargs) -> Renderer:
        r = Renderer("xoom", SIZE, ctx=gl_context, **kwargs)
        made.append(r)
        return r

    yield make
    for r in made:
        r.close()


def test_close_twice_and_inside_with_does_nothing(gl_context):
    with Renderer("droid", SIZE, ctx=gl_context) as r:
        r.close()
        assert r.closed
    r.close()


def test_render_after_close_is_a_render_error(own_renderer):
    r = own_renderer()
    scene = Scene.from_dict(sphere_scene({"type": "reflection"}))
    trk = tracking(("hiro", *facing_pose(300)))
    assert r.render(scene, gradient_image(), trk).image.shape == (SIZE[1], SIZE[0], 3)
    r.close()
    with pytest.raises(RenderError, match=r"render\(\): this Renderer \('xoom'\) was closed"):
        r.render(scene, gradient_image(), trk)


@pytest.mark.parametrize(
    ("kwargs", "key", "message"),
    [
        ({"ctx": "x"}, "ctx", r"ctx must be a moderngl\.Context or None, got 'x'"),
        ({"device": 5}, "device", r"device must be a profile name .* got 5"),
        ({"device": None}, "device", r"device must be a profile name .* got None"),
        ({"size": (640.0, 480)}, "size", r"size must be two integers, got \(640\.0, 480\)"),
        ({"size": (1, 480)}, "size", r"\[2, 8192\] \(andar_py\.limits\.MAX_RENDER_SIZE_PX\)"),
        ({"size": "big"}, "size", r"size must be \(width, height\), got 'big'"),
        ({"mode": "lenient"}, "mode", r"mode must be 'strict' or 'emulate', got 'lenient'"),
        ({"mode": ["strict"]}, "mode", r"mode must be 'strict' or 'emulate', got \['strict'\]"),
    ],
)
def test_wrong_constructor_arguments_are_config_errors_before_any_gl(
    monkeypatch, kwargs, key, message
):
    import moderngl

    def no_context(**kw):
        raise AssertionError("a GL context was created before the arguments were checked")

    monkeypatch.setattr(moderngl, "create_standalone_context", no_context)
    with pytest.raises(ConfigError, match=message) as exc:
        Renderer(**kwargs)
    assert exc.value.key == key


@pytest.mark.parametrize(
    ("kwargs", "key", "message"),
    [
        ({"camera": 5}, "camera", "camera must be a CameraParams or None, got 5"),
        ({"tracking": 5}, "tracking", "tracking must be a TrackingResult .* got 5"),
        ({"scene": "scene.yaml"}, "scene", "scene must be a Scene, got str"),
        ({"keep_intermediates": "yes"}, "keep_intermediates", "must be True or False"),
    ],
)
def test_wrong_render_arguments_are_config_errors(own_renderer, kwargs, key, message):
    r = own_renderer()
    args = {
        "scene": Scene.from_dict(sphere_scene({"type": "diffuse"})),
        "frame": gradient_image(),
        "tracking": tracking(("hiro", *facing_pose(300))),
        **kwargs,
    }
    with pytest.raises(ConfigError, match=message) as exc:
        r.render(args.pop("scene"), args.pop("frame"), args.pop("tracking"), **args)
    assert exc.value.key == key
    # the renderer still works after refusing the call
    assert r.render(Scene.from_dict({}), gradient_image(), None, camera=camera()).passes


def test_a_tracking_result_with_a_wrong_camera_is_a_config_error(own_renderer):
    from .helpers import Tracking

    bad = Tracking((), camera="camera_para.dat")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"tracking\.camera must be a CameraParams") as exc:
        own_renderer().render(Scene.from_dict({}), np.zeros((8, 8, 3), np.uint8), bad)
    assert exc.value.key == "tracking.camera"


@pytest.mark.parametrize(
    "pose",
    [np.eye(4), Pose("hiro", np.eye(3)), Pose("hiro", np.full((4, 4), np.nan))],
    ids=["bare-matrix", "3x3-modelview", "nan-modelview"],
)
def test_a_tracking_result_whose_pose_has_no_usable_modelview_is_a_config_error(own_renderer, pose):
    from .helpers import Tracking

    class Poses(Tracking):
        def get(self, name):
            return pose

    scene = Scene.from_dict(sphere_scene({"type": "diffuse"}))
    with pytest.raises(ConfigError, match=r"tracking\.get\('hiro'\) must give a pose whose") as e:
        own_renderer().render(scene, gradient_image(), Poses((), camera()))
    assert e.value.key == "tracking"


def test_a_broken_egl_driver_is_one_stderr_line_from_the_cli(tmp_path):
    env = {**os.environ, "GALLIUM_DRIVER": "bogus"}
    proc = subprocess.run(
        [sys.executable, "-m", "andar_py.cli", "demo", "--out", str(tmp_path / "out")],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    lines = proc.stderr.splitlines()
    assert proc.returncode != 0, (
        "GALLIUM_DRIVER=bogus did not stop EGL here: this test needs Mesa's EGL as the driver "
        "(Debian/Ubuntu: apt-get install libegl-mesa0 libgl1-mesa-dri)"
    )
    assert proc.returncode == 2, proc.stderr
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    line = lines[0]
    assert line.startswith("andar demo: error: no EGL OpenGL context could be created")
    # The CLI quiets EGL's own logging (EGL_LOG_LEVEL), so the one line is andar's alone.
    assert "no EGL OpenGL context could be created" in line and "GALLIUM_DRIVER" in line
    assert "apt-get install libegl-mesa0 libgl1-mesa-dri" in line
    assert "unset GALLIUM_DRIVER (now 'bogus')" in line
    assert not (tmp_path / "out").exists()
