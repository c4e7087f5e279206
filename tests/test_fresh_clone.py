"""The repository is self-contained: what the tests read is in it, and what it ships is packaged."""

from __future__ import annotations

import fnmatch
import re
import sys
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib
from _support import outside_reads

REPO = Path(__file__).resolve().parents[1]
FIXTURES = REPO / "tests" / "fixtures"


_NOT_SOURCES = {"__pycache__", "andar_out", "build", "dist", "_failures"}


def _repo_files(under: str = "") -> list[str]:
    """Repository-relative paths of the source files under ``under`` (no git needed).

    Skips what a checkout's own runs create: hidden folders (``.git``, ``.venv``, caches),
    ``__pycache__``, build outputs, the demo's ``andar_out`` and golden-failure dumps.
    """
    found = []
    for path in sorted((REPO / under).rglob("*")):
        rel = path.relative_to(REPO)
        parts = rel.parts
        if any(p.startswith(".") or p in _NOT_SOURCES or p.endswith(".egg-info") for p in parts):
            continue
        if path.is_file() and path.suffix != ".pyc":
            found.append(rel.as_posix())
    return found


def test_a_file_beside_the_repository_is_refused():
    target = REPO.parent / "not-in-the-repository.txt"
    before = len(outside_reads.REFUSED)
    with pytest.raises(PermissionError, match="outside the repository"):
        target.open(encoding="utf-8")
    assert outside_reads.REFUSED[before:] == [str(target)]
    del outside_reads.REFUSED[before:]  # this test's own refusal is the expected one


def test_files_inside_the_repository_and_the_temp_folder_are_allowed(tmp_path):
    (tmp_path / "x.txt").write_text("ok", encoding="utf-8")
    assert (tmp_path / "x.txt").read_text(encoding="utf-8") == "ok"
    assert (REPO / "pyproject.toml").read_bytes()


def test_no_tracked_file_refers_to_a_folder_beside_the_repository():
    pattern = re.compile(r"\.\./shared|ANDAR_FIXTURES|shared/fixtures|shared/corpora")
    offenders = []
    for rel in _repo_files():
        path = REPO / rel
        if path.suffix in {".png", ".jpg", ".pdf", ".raw", ".dat", ".patt"}:
            continue
        if rel == "tests/test_fresh_clone.py":  # this test names what it looks for
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        offenders += [f"{rel}: {m.group(0)!r}" for m in pattern.finditer(text)]
    assert not offenders


def _sources_table(sources: Path) -> dict[str, list[str]]:
    """``{subfolder: [file names]}`` from the tables of a fixtures SOURCES.md."""
    listed: dict[str, list[str]] = {}
    folder = None
    for line in sources.read_text(encoding="utf-8").splitlines():
        heading = re.match(r"## (\S+)/", line)
        if heading:
            folder = heading.group(1)
            listed[folder] = []
        elif folder and line.startswith("| ") and not line.startswith(("| file", "|---")):
            listed[folder].append(line.split("|")[1].strip())
    return listed


def test_every_vendored_fixture_is_listed_with_its_origin_and_every_listed_one_exists():
    root = FIXTURES / "artoolkit"
    listed = _sources_table(root / "SOURCES.md")
    assert set(listed) == {"andar", "artoolkitx", "nyartoolkit"}
    on_disk = {
        d.name: sorted(f.name for f in d.iterdir() if f.is_file())
        for d in root.iterdir()
        if d.is_dir()
    }
    assert on_disk == {k: sorted(v) for k, v in listed.items()}


def test_every_non_python_file_the_packages_hold_is_package_data():
    """``pip install .`` (not editable) ships profiles, shaders, manifests and bundled data."""
    config = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    patterns = config["tool"]["setuptools"]["package-data"]
    missing = []
    for package, globs in patterns.items():
        for rel in _repo_files(package):
            inner = rel[len(package) + 1 :]
            if rel.endswith(".py"):
                continue
            if not any(fnmatch.fnmatch(inner, g) for g in globs):
                missing.append(rel)
    assert not missing, f"tracked files a wheel would leave out: {missing}"
    assert set(patterns) == {"andar_py", "glsl_es", "android_bridge"}
