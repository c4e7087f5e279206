"""Helpers for the device tests: DeviceContexts on the shared session GL context."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

SHADERS = Path(__file__).resolve().parent / "shaders"
SIZE = (64, 48)  # px: small screens keep the GL tests fast

QUAD = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]], dtype=np.float32)


@pytest.fixture
def make_dc(gl_context) -> Iterator[Callable[..., object]]:
    """Factory: ``make_dc("droid", "strict", size=...)`` sharing the session context."""
    from andar_py.device.gles import DeviceContext

    made: list[DeviceContext] = []

    def make(profile: str = "droid", mode: str = "emulate", size=SIZE) -> DeviceContext:
        dc = DeviceContext(profile, mode, size=size, ctx=gl_context)
        made.append(dc)
        return dc

    yield make
    for dc in made:
        dc.release()


def program(dc, vert: str, frag: str, label: str = "test"):
    """A program from tests/device/shaders (or a shipped glsl_es name)."""
    from andar_py.render.programs import load_source

    def src(name: str):
        path = SHADERS / name
        return load_source(path if path.is_file() else name, profile=dc.profile.name)

    return dc.program(label, src(vert), src(frag))


def quad(dc):
    """A full-screen triangle-strip quad (a_position in NDC)."""
    return dc.geometry("quad", {"a_position": QUAD})


def draw_sample(dc, tex, *, frag: str = "sample.frag", uniform: str = "u_tex") -> np.ndarray:
    """Draw ``tex`` over the whole screen and return the centre pixel (RGBA, uint8)."""
    prog = program(dc, "quad.vert", frag, label="sample")
    dc.bind_framebuffer("screen")
    dc.clear((0.2, 0.4, 0.6, 1.0))
    dc.draw(prog, quad(dc), textures={uniform: tex}, mode="triangle_strip", depth_test=False)
    img = dc.read(components=4, bgr=False)
    return img[img.shape[0] // 2, img.shape[1] // 2]
