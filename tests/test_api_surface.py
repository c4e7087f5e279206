"""The public surface DESIGN.md and the README promise, pinned so no refactor drops a name.

``andar_py.__all__`` and the CLI's command list are pinned exactly (adding a name is a decision:
update the pin with it); the promised parameters, fields, flags and the exception tree are
pinned as "at least these", so that code may grow but never silently lose what users call.
Every documented limit (:mod:`andar_py.limits`) must be listed in the README's "Limits" section.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import re
from pathlib import Path

import pytest

import andar_py
from andar_py import errors, limits
from andar_py.cli import build_parser

PUBLIC_NAMES = {
    # errors
    "AndarError",
    "ConfigError",
    "FileAccessError",
    "FormatError",
    "ProfileError",
    "ProfileViolation",
    "RenderError",
    "SceneError",
    "ShaderError",
    "TrackingError",
    # the pipeline, in DESIGN.md's order
    "CameraParams",
    "Pattern",
    "MarkerSpec",
    "Tracker",
    "TrackingResult",
    "MarkerPose",
    "Scene",
    "Renderer",
    "Frame",
    "DeviceContext",
    "DeviceProfile",
    "FrameTrace",
    "FrameCost",
    "estimate",
    "load_profile",
    "validate_shader",
    "__version__",
}


def test_the_package_exports_exactly_the_promised_names():
    assert set(andar_py.__all__) == PUBLIC_NAMES
    assert len(andar_py.__all__) == len(PUBLIC_NAMES), "a name is exported twice"
    assert set(dir(andar_py)) >= PUBLIC_NAMES


@pytest.mark.parametrize("name", sorted(PUBLIC_NAMES))
def test_every_exported_name_resolves(name):
    value = getattr(andar_py, name)
    assert value is not None
    if inspect.isclass(value) or inspect.isfunction(value):
        assert value.__doc__, f"andar_py.{name} has no docstring"


# (object, attribute) pairs the contract calls: methods, classmethods and properties
PROMISED_ATTRIBUTES = {
    "CameraParams": ["load", "save", "resized", "artoolkit_resized", "gl_projection", "from_fov",
                     "from_dict", "to_dict", "project", "width", "height", "K", "dist", "size"],
    "Pattern": ["load", "parse", "save", "resolution", "image", "match"],
    "Tracker": ["process", "reset"],
    "TrackingResult": ["markers", "width", "height", "ms", "get", "to_json"],
    "MarkerPose": ["name", "confidence", "corners", "rotation", "translation", "modelview",
                   "error_px", "to_json"],
    "MarkerSpec": ["name", "pattern", "size_mm"],
    "Scene": ["load", "from_dict", "objects", "markers", "marker_names"],
    "Renderer": ["render", "close", "plan", "__enter__", "__exit__"],
    "Frame": ["image", "trace", "stats", "passes"],
    "FrameTrace": ["events", "meta", "save", "load", "dumps", "loads", "to_json", "from_json"],
    "FrameCost": ["device", "ms", "fps", "breakdown", "to_json"],
    "DeviceProfile": ["name", "limits", "extensions", "fragment_highp", "depth_texture",
                      "renderer", "has_extension", "to_dict"],
}  # fmt: skip


def _has(cls: type, attr: str) -> bool:
    if hasattr(cls, attr):
        return True
    return dataclasses.is_dataclass(cls) and attr in {f.name for f in dataclasses.fields(cls)}


@pytest.mark.parametrize("name", sorted(PROMISED_ATTRIBUTES))
def test_the_promised_methods_and_fields_exist(name):
    cls = getattr(andar_py, name)
    missing = [a for a in PROMISED_ATTRIBUTES[name] if not _has(cls, a)]
    assert missing == [], f"andar_py.{name} lost {missing}"


# callable -> parameters the contract passes (by name, or positionally in this order)
PROMISED_PARAMETERS = {
    "CameraParams.load": ["path"],
    "Pattern.load": ["path"],
    "Tracker": ["camera", "specs"],
    "MarkerSpec": ["name", "pattern", "size_mm"],
    "Scene.load": ["path"],
    "Renderer": ["device", "size", "mode"],
    "Renderer.render": ["scene", "frame", "tracking", "camera"],
    "estimate": ["trace", "profile"],
    "validate_shader": ["path", "device", "defines"],
    "load_profile": ["name_or_path"],
    "AndarError": ["message", "path", "key", "value"],
    "ProfileViolation": ["rule", "call", "profile", "detail"],
}


@pytest.mark.parametrize("target", sorted(PROMISED_PARAMETERS))
def test_the_promised_parameters_keep_their_names_and_order(target):
    obj = andar_py
    for part in target.split("."):
        obj = getattr(obj, part)
    params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
    promised = PROMISED_PARAMETERS[target]
    assert [p for p in params if p in promised] == promised, f"{target}{inspect.signature(obj)}"


def test_the_exception_tree_is_the_documented_one():
    for name in PUBLIC_NAMES:
        value = getattr(andar_py, name)
        if inspect.isclass(value) and name.endswith(("Error", "Violation")):
            assert issubclass(value, errors.AndarError), name
            assert getattr(errors, name) is value
    assert issubclass(andar_py.ConfigError, ValueError)  # callers may catch ValueError
    err = andar_py.FormatError("bad", path="cam.yaml", key="K", value=[1, 2])
    assert err.fields() == {"path": "cam.yaml", "key": "K", "value": "[1, 2]"}
    violation = andar_py.ProfileViolation("npot_wrap", "texture(...)", "droid")
    assert set(violation.fields()) == {"rule", "call", "profile"}


# The README's "Command line" synopsis: every command and the flags it lists.
COMMANDS = {
    "demo": ({"--device", "--mode", "--out", "--json"}, []),
    "track": (
        {"--camera", "--marker", "--estimator", "--threshold", "--continuous", "--nv21",
         "--yuv-format", "--json"},
        ["frames"],
    ),
    "render": (
        {"--frame", "--camera", "--marker", "--device", "--mode", "--out", "--json"},
        ["scene"],
    ),
    "validate": ({"--device", "--define", "--json"}, ["paths"]),
    "bench": ({"--out", "--quick", "--device", "--json"}, ["what"]),
    "devices": ({"--json"}, ["name"]),
    "bundle": ({"--device", "--scene", "--camera", "--marker", "--out", "--json"}, []),
}  # fmt: skip


def _subcommands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def test_the_cli_has_exactly_the_documented_commands():
    assert set(_subcommands()) == set(COMMANDS)


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_each_command_keeps_its_documented_flags_and_arguments(command):
    sub = _subcommands()[command]
    flags = {s for a in sub._actions for s in a.option_strings}
    positionals = [a.dest for a in sub._actions if not a.option_strings]
    want_flags, want_positionals = COMMANDS[command]
    assert want_flags - flags == set(), f"andar {command} lost {sorted(want_flags - flags)}"
    assert positionals == want_positionals


def test_bench_keeps_both_of_its_modes():
    what = next(a for a in _subcommands()["bench"]._actions if a.dest == "what")
    assert set(what.choices) >= {"devices", "tradeoffs"}


# --------------------------------------------------------------------------- limits


def _readme_limits() -> str:
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    found = re.search(r"^## Limits\n(.*?)(?=^## )", readme, flags=re.S | re.M)
    assert found, "README.md has no '## Limits' section"
    return found.group(1)


def test_every_documented_limit_is_a_positive_number_named_in_the_readme():
    section = _readme_limits()
    names = limits.__all__
    assert names, "andar_py.limits documents no limit"
    for name in names:
        value = getattr(limits, name)
        assert isinstance(value, (int, float)) and value > 0, name
        assert f"`{name}`" in section, f"README's Limits section does not list {name}"
    listed = set(re.findall(r"`(MAX_[A-Z0-9_]+)`", section))
    assert listed <= set(names), f"README lists limits the code lacks: {listed - set(names)}"
