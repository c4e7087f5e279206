"""Shared helpers for the shader tests: the corpus folder and its comment markers."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

CORPUS = Path(__file__).resolve().parent / "corpus"
_EXPECT = re.compile(r"//\s*expect:\s*([a-z_]+)")
_DEVICE = re.compile(r"//\s*device:\s*(\S+)")
_DEVICES = re.compile(r"//\s*devices:\s*(.+)$", re.M)
_PAIR = re.compile(r"//\s*pair:\s*(\S+)")
_INCLUDE = re.compile(r'#\s*include\s+"([^"]+)"')


@dataclass(frozen=True)
class CorpusCase:
    """One corpus shader and what its markers ask for."""

    path: Path
    device: str
    pair: Path | None
    expected: tuple[tuple[str, int, str], ...]  # (file, line, rule)


def _expectations(path: Path, seen: set[Path]) -> list[tuple[str, int, str]]:
    if path in seen:
        return []
    seen.add(path)
    out = []
    for lineno, line in enumerate(path.read_text().splitlines(), start=1):
        for m in _EXPECT.finditer(line):
            out.append((str(path), lineno, m.group(1)))
        inc = _INCLUDE.search(line)
        if inc:
            out.extend(_expectations(CORPUS / "include" / inc.group(1), seen))
    return out


def corpus_case(name: str) -> CorpusCase:
    path = CORPUS / name
    text = path.read_text()
    device = _DEVICE.search(text)
    pair = _PAIR.search(text)
    return CorpusCase(
        path=path,
        device=device.group(1) if device else "droid",
        pair=CORPUS / pair.group(1) if pair else None,
        expected=tuple(_expectations(path, set())),
    )


def corpus_names(prefix: str) -> list[str]:
    return sorted(
        p.name
        for p in CORPUS.iterdir()
        if p.name.startswith(prefix) and p.suffix in (".vert", ".frag")
    )


def corpus_devices(name: str, default: list[str]) -> list[str]:
    m = _DEVICES.search((CORPUS / name).read_text())
    return m.group(1).split() if m else default


@pytest.fixture
def corpus() -> Path:
    return CORPUS


_GOOD_FOR = re.compile(r"//\s*good-for:\s*(.+)$", re.M)


def corpus_good_for(name: str) -> set[str]:
    """The rules a good_* shader is written to pass (its ``// good-for:`` marker)."""
    m = _GOOD_FOR.search((CORPUS / name).read_text(encoding="utf-8"))
    return set(m.group(1).split()) if m else set()


def require_gles_driver():
    """The real OpenGL ES driver, or a test failure that says how to install it (never a skip:
    CI has Mesa, so the driver checks run for real)."""
    from andar_py.glsl.driver import DriverUnavailable, get_driver

    try:
        return get_driver()
    except DriverUnavailable as exc:
        pytest.fail(f"no OpenGL ES driver for the second-opinion tests: {exc}")
