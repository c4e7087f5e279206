"""Renderer fixtures: one Renderer per (device, mode) on the session GL context; goldens."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from andar_py.render import Renderer

from .helpers import SIZE

GOLDEN_DIR = Path(__file__).resolve().parents[1] / "golden"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--regen-golden",
        action="store_true",
        default=False,
        help="rewrite tests/golden/*.png from the current renders instead of comparing",
    )


@pytest.fixture(scope="session")
def _renderers(gl_context):
    cache: dict[tuple, Renderer] = {}
    yield cache
    for r in cache.values():
        r.close()


@pytest.fixture
def renderer(gl, _renderers) -> Callable[..., Renderer]:
    """``renderer(device, mode, size)``: a Renderer cached per key, on the test context."""

    def make(device: str = "xoom", mode: str = "emulate", size: tuple[int, int] = SIZE) -> Renderer:
        key = (device, mode, size)
        if key not in _renderers:
            _renderers[key] = Renderer(device, size, mode, ctx=gl)
        return _renderers[key]

    return make


@pytest.fixture
def regen_golden(request) -> bool:
    # Registered only when this conftest is an initial one (run `pytest tests/render ...`).
    return bool(request.config.getoption("--regen-golden", default=False))


@pytest.fixture
def golden_dir() -> Path:
    return GOLDEN_DIR
