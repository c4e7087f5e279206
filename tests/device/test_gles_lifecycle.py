"""DeviceContext's lifecycle and arguments: release is idempotent, use after it is a clear
RenderError, wrong argument types are ConfigErrors naming the argument, geometry rewrites
are checked and traced, and what the EGL driver prints is folded into the one error."""

from __future__ import annotations

import os

import numpy as np
import pytest

from andar_py.device.gles import DeviceContext
from andar_py.device.trace import Upload
from andar_py.errors import ConfigError, RenderError

from .conftest import SIZE, program, quad

TRIANGLE = np.array([[-1, -1], [1, -1], [-1, 1]], np.float32)  # the lower-left half, NDC


def test_release_twice_does_nothing(make_dc):
    dc = make_dc("droid")
    dc.release()
    dc.release()
    assert "released" in repr(dc)


@pytest.mark.parametrize(
    "use",
    [
        lambda dc: dc.texture("t", (4, 4), 4),
        lambda dc: dc.begin_frame(),
        lambda dc: dc.bind_framebuffer("screen"),
        lambda dc: dc.read(),
        lambda dc: dc.trace,
        lambda dc: dc.end_frame(),
        lambda dc: dc.geometry("g", {"a_position": TRIANGLE}),
    ],
)
def test_use_after_release_is_a_render_error(make_dc, use):
    dc = make_dc("droid")
    dc.release()
    with pytest.raises(RenderError, match="was released; create a new DeviceContext"):
        use(dc)


def test_the_gl_context_of_a_released_device_context_refuses_use():
    dc = DeviceContext("xoom", size=(16, 16))
    dc.release()
    with pytest.raises(RenderError, match=r"ctx\.finish: the GL context .* was released"):
        dc.ctx.finish()


@pytest.mark.parametrize(
    ("kwargs", "key", "message"),
    [
        ({"ctx": "x"}, "ctx", "ctx must be a moderngl.Context or None, got 'x'"),
        ({"profile": 5}, "profile", "profile must be a DeviceProfile, a bundled profile name"),
        ({"mode": "lenient"}, "mode", "mode must be 'strict' or 'emulate', got 'lenient'"),
        ({"size": (64.5, 48)}, "size", "size must be two integers"),
        ({"size": "big"}, "size", "size must be"),
    ],
)
def test_wrong_arguments_are_config_errors_before_any_gl_context(monkeypatch, kwargs, key, message):
    import moderngl

    def no_context(**kw):
        raise AssertionError("a GL context was created before the arguments were checked")

    monkeypatch.setattr(moderngl, "create_standalone_context", no_context)
    args = {"profile": "droid", **kwargs}
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")) as exc:
        DeviceContext(args.pop("profile"), **args)
    assert exc.value.key == key


def _solid(dc):
    return program(dc, "quad.vert", "solid.frag", label="solid")


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda dc: dc.clear(viewport=(1, 2)), r"viewport must be \(x, y, width, height\)"),
        (lambda dc: dc.clear(viewport=(0, 0, None, 3)), "viewport must be .* integers"),
        (lambda dc: dc.clear(viewport=(0, 0, -5, 5)), "is not inside the 64x48 target"),
        (lambda dc: dc.read(viewport=(0, 0, 4)), r"viewport must be \(x, y, width, height\)"),
        (lambda dc: dc.read(viewport=(0, 0, 4.5, 4)), "viewport must be .* integers"),
        (lambda dc: dc.read(viewport=(0, 0, 65, 48)), "is not inside the 64x48 target"),
        (lambda dc: dc.draw(_solid(dc), quad(dc), vertices="3"), "must be integers"),
        (lambda dc: dc.draw(_solid(dc), quad(dc), first=1.0), "must be integers"),
        (lambda dc: dc.draw(_solid(dc), quad(dc), vertices=5), "the geometry has 4 vertices"),
        (lambda dc: dc.draw(_solid(dc), quad(dc), first=2, vertices=3), "has 4 vertices"),
        (lambda dc: dc.draw(_solid(dc), quad(dc), textures=[1]), "textures must be a mapping"),
        (lambda dc: dc.draw(_solid(dc), quad(dc), uniforms=[1]), "uniforms must be a mapping"),
        (lambda dc: dc.geometry("g", {"a_position": np.zeros((0, 2))}), "hold no vertices"),
        (
            lambda dc: dc.upload(dc.texture("t", (4, 4), 4), np.zeros((4, 4, 4), np.uint8), face=0),
            "face= is for cube maps",
        ),
    ],
    ids=[
        "clear-short",
        "clear-none",
        "clear-negative",
        "read-short",
        "read-float",
        "read-outside",
        "draw-vertices-str",
        "draw-first-float",
        "draw-past-end",
        "draw-range-past-end",
        "draw-textures-list",
        "draw-uniforms-list",
        "geometry-empty",
        "upload-face-on-2d",
    ],
)
def test_wrong_call_arguments_are_config_errors_not_gl_errors(make_dc, call, message):
    dc = make_dc("droid")
    with pytest.raises(ConfigError, match=message):
        call(dc)
    assert [e for e in dc.trace.events if e.kind.value in ("clear", "draw", "readback")] == []


def _lit_pixels(dc, geom) -> int:
    prog = program(dc, "quad.vert", "solid.frag", label="solid")
    dc.bind_framebuffer("screen")
    dc.clear((0, 0, 0, 1))
    dc.draw(prog, geom, uniforms={"u_color": (1, 1, 1, 1)}, depth_test=False)
    return int((dc.read()[..., 0] > 0).sum())


def test_update_geometry_rewrites_the_buffers_and_records_the_upload(make_dc):
    dc = make_dc("xoom")
    geom = dc.geometry("fold", {"a_position": TRIANGLE})
    dc.begin_frame()
    first = _lit_pixels(dc, geom)
    dc.update_geometry(geom, {"a_position": -TRIANGLE})  # the upper-right half instead
    second = _lit_pixels(dc, geom)
    img = dc.read()
    assert abs(first - SIZE[0] * SIZE[1] / 2) <= SIZE[0] and abs(second - first) <= SIZE[0]
    assert img[0, -1, 0] > 0 and img[-1, 0, 0] == 0  # top-right lit, bottom-left not
    (up,) = [e for e in dc.trace.of(Upload) if e.resource == "buffer"]
    assert up == Upload("fold.a_position", 3 * 2 * 4, "float32x2", (3, 1), "buffer")


def test_update_geometry_checks_what_it_is_given(make_dc):
    dc = make_dc("xoom")
    geom = dc.geometry("fold", {"a_position": TRIANGLE, "a_texcoord": np.zeros((3, 3))})
    with pytest.raises(ConfigError, match="has 4 rows, not 3"):
        dc.update_geometry(geom, {"a_position": np.zeros((4, 2))})
    with pytest.raises(ConfigError, match="has 3 components per vertex, the buffer holds 2"):
        dc.update_geometry(geom, {"a_position": np.zeros((3, 3))})
    with pytest.raises(ConfigError, match="it has no attribute 'a_normal'"):
        dc.update_geometry(geom, {"a_normal": np.zeros((3, 3))})
    with pytest.raises(ConfigError, match="non-finite"):
        dc.update_geometry(geom, {"a_texcoord": np.full((3, 3), np.nan)})
    with pytest.raises(ConfigError, match="needs a Geometry"):
        dc.update_geometry("fold", {"a_position": TRIANGLE})  # type: ignore[arg-type]
    assert dc.trace.of(Upload) == []  # nothing written when a check fails


def test_native_egl_output_is_folded_into_the_one_error(monkeypatch, capfd):
    import moderngl

    def failing(**kwargs):
        os.write(2, b"libEGL warning: egl: failed to create dri2 screen\n" * 2)
        raise RuntimeError("eglInitialize failed (0x3001)")

    monkeypatch.setattr(moderngl, "create_standalone_context", failing)
    monkeypatch.setenv("GALLIUM_DRIVER", "bogus")
    with pytest.raises(RenderError) as exc:
        DeviceContext("droid")
    message = str(exc.value)
    assert "eglInitialize failed (0x3001)" in message
    assert message.count("libEGL warning: egl: failed to create dri2 screen") == 1
    assert "apt-get install libegl-mesa0 libgl1-mesa-dri" in message
    assert "unset GALLIUM_DRIVER (now 'bogus')" in message
    assert "\n" not in message
    assert capfd.readouterr().err == ""  # nothing reached the real stderr


def test_native_output_of_a_working_context_still_reaches_stderr(monkeypatch, capfd):
    import moderngl

    real = moderngl.create_standalone_context

    def noisy(**kwargs):
        os.write(2, b"MESA: info: a harmless note\n")
        return real(**kwargs)

    monkeypatch.setattr(moderngl, "create_standalone_context", noisy)
    with DeviceContext("droid", size=(8, 8)) as dc:
        assert dc.screen.size == (8, 8)
    assert capfd.readouterr().err == "MESA: info: a harmless note\n"
