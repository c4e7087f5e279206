"""The package's shape: imports run down the layers only, and every room stays small.

Layers, bottom to top (a module may import its own layer and those below it):

====  ==========================================================================
0     ``errors``, ``_io``, ``_atomic``, ``_output``, ``limits``, ``data``, ``frames``
      (plain utilities: reading and writing files, image and video frames)
1     ``profiles`` (device profiles and the rule enum: data)
2     ``camera``, ``geometry``
3     ``glsl`` (the validator: knows nothing of moderngl)
4     ``device`` (the only place moderngl is used)
5     ``scene``, ``tracking``
6     ``render``
7     ``bench`` (workloads: synthetic frames, bench scenes, calibration)
8     ``studies``
9     ``commands``, ``cli``
====  ==========================================================================

``android_bridge`` sits on top of all of them; nothing in ``andar_py`` imports it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("andar_py", "android_bridge")
LAYERS = {
    **dict.fromkeys(
        ("errors", "_io", "_atomic", "_output", "limits", "data", "frames", "__init__"), 0
    ),
    "profiles": 1,
    "camera": 2,
    "geometry": 2,
    "glsl": 3,
    "device": 4,
    "scene": 5,
    "tracking": 5,
    "render": 6,
    "bench": 7,
    "studies": 8,
    "commands": 9,
    "cli": 9,
}
MAX_MODULE_LINES = 800
MAX_FUNCTION_LINES = 120
#: Modules allowed to import moderngl / glcontext (the GPU boundary).
GL_ROOMS = ("device",)


def _modules() -> list[Path]:
    return sorted(p for pkg in PACKAGES for p in (REPO / pkg).rglob("*.py"))


def _imports(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in ``path``, function-level ones too."""
    rel = path.relative_to(REPO).with_suffix("")
    package = list(rel.parts[:-1])
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                if node.module:
                    found.append((node.lineno, ".".join([*base, node.module])))
                else:
                    found += [(node.lineno, ".".join([*base, a.name])) for a in node.names]
            elif node.module:
                found.append((node.lineno, node.module))
    return found


def _room(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(REPO)))
def test_imports_run_down_the_layers(path: Path) -> None:
    rel = path.relative_to(REPO)
    if rel.parts[0] == "android_bridge":
        bad = [f"{rel}:{n}: {m}" for n, m in _imports(path) if m.startswith("andar_py.cli")]
        assert not bad, "android_bridge may use andar_py, but not its cli"
        return
    own = rel.parts[1].removesuffix(".py")
    if rel.as_posix() == "andar_py/__init__.py":
        return  # the public facade re-exports from every layer, lazily
    level = LAYERS[own]
    problems = []
    for line, module in _imports(path):
        top = module.split(".")[0]
        if top == "android_bridge":
            problems.append(f"{rel}:{line} imports {module} (android_bridge sits above andar_py)")
        elif top in ("moderngl", "glcontext") and own not in GL_ROOMS:
            problems.append(f"{rel}:{line} imports {module} outside the device layer")
        elif top == "andar_py" and module != "andar_py":
            room = _room(module)
            if room != own and LAYERS[room] > level:
                problems.append(
                    f"{rel}:{line} ({own}, layer {level}) imports {module} "
                    f"({room}, layer {LAYERS[room]})"
                )
    assert not problems, "\n".join(problems)


def test_every_room_has_a_layer() -> None:
    rooms = {
        p.relative_to(REPO / "andar_py").parts[0].removesuffix(".py")
        for p in (REPO / "andar_py").rglob("*.py")
    }
    assert rooms <= set(LAYERS), sorted(rooms - set(LAYERS))


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(REPO)))
def test_modules_and_functions_stay_small(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    lines = len(text.splitlines())
    assert lines <= MAX_MODULE_LINES, f"{path.name}: {lines} lines (limit {MAX_MODULE_LINES})"
    long = [
        f"{node.name} ({node.end_lineno - node.lineno + 1} lines, line {node.lineno})"
        for node in ast.walk(ast.parse(text))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES
    ]
    assert not long, f"{path.name}: functions over {MAX_FUNCTION_LINES} lines: {long}"
