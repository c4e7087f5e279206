"""The device layer's shape: its public names stay, moderngl stays inside it, and each of its
modules and functions stays small enough to read."""

from __future__ import annotations

import ast
from pathlib import Path

import andar_py

PACKAGE = Path(andar_py.__file__).resolve().parent
MAX_MODULE_LINES = 800
MAX_FUNCTION_LINES = 120


def test_the_public_names_of_the_device_context_are_where_they_were():
    import andar_py.device as device
    import andar_py.device.gles as gles

    assert device.DeviceContext is gles.DeviceContext
    assert device.Mode is gles.Mode
    for name in (
        "CUBE_FACES",
        "CubeMap",
        "DeviceContext",
        "Framebuffer",
        "Geometry",
        "Mode",
        "Program",
        "Renderbuffer",
        "Texture",
    ):
        assert name in gles.__all__ and getattr(gles, name) is not None


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module.split(".")[0])
    return found


def test_moderngl_is_imported_only_by_the_device_layer():
    outside = [
        str(path.relative_to(PACKAGE))
        for path in sorted(PACKAGE.rglob("*.py"))
        if "moderngl" in _imports(path) and path.relative_to(PACKAGE).parts[0] != "device"
    ]
    assert outside == []


def test_device_context_modules_and_functions_are_small():
    too_big = []
    for path in sorted((PACKAGE / "device" / "gles").glob("*.py")):
        text = path.read_text(encoding="utf-8")
        if len(text.splitlines()) > MAX_MODULE_LINES:
            too_big.append(f"{path.name}: {len(text.splitlines())} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    too_big.append(f"{path.name}: {node.name} is {length} lines")
    assert too_big == []
