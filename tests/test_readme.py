"""The README's quick start is real code: run it as a user would and check what it writes."""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import cv2
import numpy as np

README = Path(__file__).resolve().parents[1] / "README.md"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_readme_quick_start_is_under_15_lines_and_writes_a_png(tmp_path, monkeypatch, capsys):
    blocks = _python_blocks()
    assert blocks, "README.md has no ```python quick start block"
    quick = blocks[0]
    assert len(quick.strip().splitlines()) <= 15
    script = tmp_path / "quickstart.py"
    script.write_text(quick, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(script), run_name="__main__")
    image = cv2.imread(str(tmp_path / "quickstart.png"))
    assert image is not None and image.shape == (480, 640, 3)
    printed = capsys.readouterr().out
    # The reflective sphere needs the cube map and the reflection pass, and the Droid is slow.
    assert "cube_map[hiro]" in printed and "reflection[ball]" in printed
    fps = float(printed.split()[-1])
    assert 0.5 < fps < 60.0
    # Something was drawn over the camera frame where the marker is.
    from andar_py.bench.synth import default_frame

    diff = np.abs(image.astype(np.int16) - default_frame().image.astype(np.int16)).sum(axis=2)
    assert (diff > 30).sum() > 2000


def _shell_blocks() -> list[str]:
    return re.findall(r"```\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_readme_install_and_test_commands_are_the_ones_ci_runs_in_its_isolated_clone():
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    install, test = _shell_blocks()[:2]
    assert install.strip().endswith("pip install -e '.[test]' && andar demo")
    assert test.strip() == "python -m pytest -q"
    isolated = ci[ci.index("git clone") :]  # after the clone into an empty folder
    assert f"\n{install.strip()}\n" in isolated
    assert f"\n{test.strip()}\n" in isolated
