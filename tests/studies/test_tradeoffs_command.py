"""``andar bench tradeoffs --quick``: schema of --json, files written, atomic writes."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from andar_py import _io
from andar_py.cli import main
from andar_py.errors import FileAccessError
from andar_py.studies import STUDY_NAMES, run_tradeoffs

OUTPUTS = ("tradeoffs.md", "tradeoffs.json", "tradeoffs.png")


def _number_or_null(x: Any) -> bool:
    return x is None or (isinstance(x, (int, float)) and math.isfinite(x))


def test_quick_run_prints_the_documented_json_and_writes_three_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], gl_context: Any
) -> None:
    rc = main(["bench", "tradeoffs", "--quick", "--json", "--out", str(tmp_path)])
    out, err = capsys.readouterr()
    assert rc == 0, err
    doc = json.loads(out)
    assert list(doc) == ["studies"]
    assert [s["name"] for s in doc["studies"]] == list(STUDY_NAMES)
    for study in doc["studies"]:
        assert set(study) == {"name", "knob", "settings"} and study["settings"]
        for s in study["settings"]:
            assert set(s) == {"value", "error", "error_unit", "ms", "ms_model"}
            assert isinstance(s["value"], str) and isinstance(s["error_unit"], str)
            assert _number_or_null(s["error"]) and _number_or_null(s["ms"])
            mm = s["ms_model"]
            assert mm is None or (
                set(mm) == {"droid", "harmony", "xoom"} and all(map(_number_or_null, mm.values()))
            )
    assert "[" in err  # the progress bar went to stderr
    for name in OUTPUTS:
        assert (tmp_path / name).stat().st_size > 0
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left
    full = json.loads((tmp_path / "tradeoffs.json").read_text())
    assert set(full["defaults_on_pareto_front"]) == set(STUDY_NAMES)
    assert "## Are the defaults on the Pareto front?" in (tmp_path / "tradeoffs.md").read_text()


def test_a_failed_write_leaves_the_previous_files_and_no_partial_ones(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, gl_context: Any
) -> None:
    for name in OUTPUTS:
        (tmp_path / name).write_text("previous")
    real_replace = _io.os.replace

    def failing_replace(src: Any, dst: Any) -> None:
        if str(dst).endswith("tradeoffs.json"):
            raise OSError("disk full")
        real_replace(src, dst)

    monkeypatch.setattr(_io.os, "replace", failing_replace)
    args = SimpleNamespace(out=str(tmp_path), quick=True, json=False, studies=["precision"])
    with pytest.raises(FileAccessError, match=r"cannot write .*tradeoffs\.json.*disk full"):
        run_tradeoffs(args)
    assert (tmp_path / "tradeoffs.json").read_text() == "previous"
    assert (tmp_path / "tradeoffs.md").read_text().startswith("# What accuracy costs in time")
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
