"""Shared fixtures: strict numerics, hypothesis profiles, a checked GL context.

Hypothesis profiles (choose with ``HYPOTHESIS_PROFILE=...``):

- ``ci`` (default): few examples, derandomized, no deadline — fast and repeatable.
- ``thorough``: many examples, for local runs before a release.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from _support import outside_reads
from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    max_examples=40,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
settings.register_profile(
    "thorough",
    max_examples=2000,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

REPO = Path(__file__).resolve().parents[1]
FIXTURES = REPO / "tests" / "fixtures"


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    """The vendored real-world data files (``tests/fixtures/``; origins in each ``SOURCES.md``).

    Holds ``artoolkit/{andar,artoolkitx,nyartoolkit}``: files other tools wrote, kept in the
    repository so that a clone with nothing beside it runs the whole suite.
    """
    return FIXTURES


sys.addaudithook(outside_reads.audit_hook(REPO))


@pytest.fixture(autouse=True)
def _no_reads_outside_the_repo() -> Iterator[None]:
    """Fail any test that opened a file beside the repository (see ``_support.outside_reads``)."""
    before = len(outside_reads.REFUSED)
    yield
    new = outside_reads.REFUSED[before:]
    assert not new, f"this test opened files outside the repository: {new}"


@pytest.fixture(autouse=True)
def _strict_numerics() -> Iterator[None]:
    old = np.seterr(all="raise")
    try:
        yield
    finally:
        np.seterr(**old)


@pytest.fixture(scope="session")
def gl_context():
    """A real headless moderngl context (EGL; Mesa llvmpipe here).

    Fails — never skips — with instructions when no EGL driver is available.
    """
    moderngl = pytest.importorskip("moderngl")
    try:
        ctx = moderngl.create_standalone_context(backend="egl")
    except Exception as exc:  # pragma: no cover - depends on the machine
        pytest.fail(
            "no EGL OpenGL context could be created "
            f"({exc}); install Mesa's EGL and llvmpipe: "
            "'apt-get install libegl-mesa0 libgl1-mesa-dri' (Debian/Ubuntu)"
        )
    yield ctx
    ctx.release()


@pytest.fixture
def gl(gl_context):
    """The session GL context, made current and checked for GL errors before and after each test.

    Tests that create their own contexts (a ``Renderer`` without ``ctx=``) leave those current;
    GL calls on the session context must not go to them.
    """
    gl_context.__enter__()
    err = gl_context.error
    assert err == "GL_NO_ERROR", f"GL error left by an earlier test: {err}"
    yield gl_context
    err = gl_context.error
    assert err == "GL_NO_ERROR", f"GL error after the test: {err}"
