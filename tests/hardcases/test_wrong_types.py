"""Every public loader and entry point answers a wrong-typed argument with an AndarError.

A caller who passes ``None``, a number, ``bytes``, a list or a name holding a NUL byte where a
path (or a trace, a frame, a scene, a profile) belongs must get an :class:`AndarError` that
says what it got — never a ``TypeError`` / ``AttributeError`` from deep inside, and never
``open(5)`` reading file descriptor 5. ``bytes`` names are paths too (the OS's own type for
names that are not UTF-8): a reader given the name of a missing file fails as for any missing
file, a writer writes the file.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from typing import Any

import pytest

import andar_py as ar
from andar_py import _io
from andar_py._io import brief
from andar_py.data import data_path
from andar_py.errors import AndarError

from ._guards import time_limit

NUL = "bad\0name.yaml"
# relative: the test runs in its own temporary folder (a writer given it must write there)
BYTES_NAME = "caf\udce9-andar.bin"  # a Latin-1 name under a UTF-8 locale
MISSING_BYTES = os.fsencode(BYTES_NAME)
PATH_VALUES = {
    "None": None,
    "int": 5,
    "float": 3.5,
    "bytes": MISSING_BYTES,
    "NUL": NUL,
    "list": ["a.yaml"],
}


def _needle(value: Any) -> str:
    """What the message must mention: the value, its type, or (for bytes) the name it spells."""
    if isinstance(value, bytes):
        return re.escape("caf")
    if value == NUL:
        return r"NUL|\\x00|null"
    return f"{re.escape(type(value).__name__)}|{re.escape(brief(value))}"


def _camera():
    return ar.CameraParams.load(data_path("camera_para.dat")).resized(64, 48)


def _pattern():
    return ar.Pattern.load(data_path("patt.hiro"))


def _trace():
    from andar_py.device import TraceBuilder

    b = TraceBuilder(meta={"size": (64, 48)})
    b.draw("diffuse", fragments=100, cycles_per_fragment=4.0)
    return b.build()


def _bundle_verify(v: Any) -> Any:
    from android_bridge.bundle import verify_bundle

    return verify_bundle(v)


def _bundle_build(v: Any) -> Any:
    from android_bridge.bundle import build_bundle

    return build_bundle(v, "xoom")


# writers: given a bytes name they write it (or, checking only, accept it and write nothing)
WRITERS = {
    "CameraParams.save": [BYTES_NAME],
    "Pattern.save": [BYTES_NAME],
    "FrameTrace.save": [BYTES_NAME],
    "_io.write_bytes_atomic": [BYTES_NAME],
    "build_bundle": [BYTES_NAME],
    "_io.check_output_dir": [],
}

# (id, call) for every loader that takes a path
PATH_TAKERS: list[tuple[str, Callable[[Any], Any]]] = [
    ("CameraParams.load", ar.CameraParams.load),
    ("CameraParams.save", lambda v: _camera().save(v)),
    ("Pattern.load", ar.Pattern.load),
    ("Pattern.save", lambda v: _pattern().save(v)),
    ("Scene.load", ar.Scene.load),
    ("load_profile", ar.load_profile),
    ("FrameTrace.load", ar.FrameTrace.load),
    ("FrameTrace.save", lambda v: _trace().save(v)),
    ("validate_shader", ar.validate_shader),
    ("verify_bundle", _bundle_verify),
    ("build_bundle", _bundle_build),
    ("_io.load_yaml", lambda v: _io.load_yaml(v, what="scene file")),
    ("_io.load_json", lambda v: _io.load_json(v, what="trace")),
    ("_io.write_bytes_atomic", lambda v: _io.write_bytes_atomic(v, b"x")),
    ("_io.check_output_dir", _io.check_output_dir),
]


def _load_manifest(v: Any) -> Any:
    from andar_py.glsl.source import load_manifest

    return load_manifest(v)


def _load_source(v: Any) -> Any:
    from andar_py.glsl.source import load_source

    return load_source(v)


PATH_TAKERS += [
    # None is load_manifest's default (the shipped programs.yaml), not a wrong type
    ("load_manifest", _load_manifest),
    ("load_source", _load_source),
]


def _path_cases():
    for name, fn in PATH_TAKERS:
        for vid, value in PATH_VALUES.items():
            if name == "load_manifest" and value is None:
                continue
            yield pytest.param(name, fn, value, id=f"{name}({vid})")


@pytest.mark.parametrize("name, call, value", list(_path_cases()))
def test_a_loader_given_something_that_is_not_a_usable_path_raises_an_andar_error(
    name, call, value, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)  # a writer that accepted the value writes here, not in the repo
    with time_limit(30.0, what="loader"):
        if isinstance(value, bytes) and name in WRITERS:
            call(value)
            assert sorted(os.listdir(tmp_path)) == WRITERS[name]
        else:
            with pytest.raises(AndarError, match=_needle(value)):
                call(value)
    assert not any(p.startswith(".") for p in os.listdir(tmp_path))


# (id, call) for the other entry points' arguments
OTHER_CASES: list[tuple[str, Callable[[], Any]]] = [
    ("estimate(None)", lambda: ar.estimate(None, "droid")),
    ("estimate(int)", lambda: ar.estimate(5, "droid")),
    ("estimate(profile=int)", lambda: ar.estimate(_trace(), 5)),
    ("Tracker(camera=None)", lambda: ar.Tracker(None, [])),
    ("Tracker(specs=[int])", lambda: ar.Tracker(_camera(), [5])),
    (
        "Tracker.process(None)",
        lambda: ar.Tracker(_camera(), [ar.MarkerSpec("hiro", _pattern())]).process(None),
    ),
    (
        "Tracker.process(str)",
        lambda: ar.Tracker(_camera(), [ar.MarkerSpec("hiro", _pattern())]).process("frame.png"),
    ),
    ("MarkerSpec(name=None)", lambda: ar.MarkerSpec(None, _pattern())),
    ("MarkerSpec(pattern=None)", lambda: ar.MarkerSpec("hiro", None)),
    ("MarkerSpec(size_mm=str)", lambda: ar.MarkerSpec("hiro", _pattern(), size_mm="big")),
    ("Pattern.parse(None)", lambda: ar.Pattern.parse(None)),
    ("Pattern.image(str)", lambda: _pattern().image("x")),
    ("Pattern.image(None)", lambda: _pattern().image(None)),
    ("Scene.from_dict(None)", lambda: ar.Scene.from_dict(None)),
    ("Scene.from_dict(int)", lambda: ar.Scene.from_dict(5)),
    ("CameraParams.from_dat_bytes(None)", lambda: ar.CameraParams.from_dat_bytes(None)),
    ("CameraParams.from_dict(None)", lambda: ar.CameraParams.from_dict(None)),
    ("CameraParams.resized(str)", lambda: _camera().resized("a", 1)),
    ("FrameTrace.loads(None)", lambda: ar.FrameTrace.loads(None)),
    ("FrameTrace.loads(int)", lambda: ar.FrameTrace.loads(5)),
    ("FrameTrace.from_json(None)", lambda: ar.FrameTrace.from_json(None)),
    ("validate_shader(device=int)", lambda: ar.validate_shader("reflection.frag", device=5)),
    ("validate_shader(defines=int)", lambda: ar.validate_shader("reflection.frag", defines=5)),
    ("_io.parse_yaml(None)", lambda: _io.parse_yaml(None, "<x>")),
    ("_io.parse_json(int)", lambda: _io.parse_json(5, "<x>")),
    ("Renderer(device=int)", lambda: ar.Renderer(device=5, size=(64, 48))),
    ("Renderer(size=None)", lambda: ar.Renderer(device="desktop", size=None)),
    ("Renderer(ctx=str)", lambda: ar.Renderer(device="desktop", size=(64, 48), ctx="x")),
]


@pytest.mark.parametrize(
    "call",
    [pytest.param(fn, id=name) for name, fn in OTHER_CASES],
)
def test_an_entry_point_given_a_wrong_type_raises_an_andar_error(call):
    with time_limit(30.0, what="entry point"), pytest.raises(AndarError, match=r"\w{3}") as err:
        call()
    assert len(str(err.value).splitlines()) == 1, str(err.value)
