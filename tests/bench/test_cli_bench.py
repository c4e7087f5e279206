"""``andar bench devices``: its rows come from the planner, its report folder is one set, its
arguments are checked first, and a failing renderer, validator or glslang ends it with one
error line (exit 2) instead of other numbers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from andar_py.bench import EFFECTS
from andar_py.cli import main
from andar_py.errors import RenderError, ShaderError

REPO = Path(__file__).resolve().parents[2]


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    out, err = capsys.readouterr()
    assert out == ""  # no FPS table printed
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


def test_the_effect_rows_are_the_planners_effects(capsys, gl_context):
    assert main(["bench", "devices", "--device", "xoom", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["devices"]
    assert [r["effect"] for r in rows] == list(EFFECTS)
    assert {r["order"] for r in rows} == {"paper"}  # the Xoom is an immediate-mode GPU
    assert all(r["shadows"] is False for r in rows)


def test_shadows_price_the_same_frames_with_a_contact_shadow(capsys, gl_context):
    assert main(["bench", "devices", "--device", "harmony", "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(["bench", "devices", "--device", "harmony", "--shadows", "--json"]) == 0
    shadowed = json.loads(capsys.readouterr().out)
    for a, b in zip(plain["devices"], shadowed["devices"], strict=True):
        assert b["shadows"] is True and a["effect"] == b["effect"]
        if a["effect"] != "background":  # one more draw: the debug driver's cost
            assert b["cpu_ms"] > a["cpu_ms"]
    # the calibration is always on the paper's frame, which had no shadow
    assert shadowed["calibration"] == plain["calibration"]


def test_a_failing_renderer_is_one_error_line_not_other_numbers(monkeypatch, capsys):
    from andar_py.render import Renderer

    def broken(self, *a, **k):
        raise RenderError("render: the cube-map pass failed (test)")

    monkeypatch.setattr(Renderer, "render", broken)
    assert main(["bench", "devices", "--device", "droid"]) == 2
    line = _one_error_line(capsys)
    assert line == "andar bench: error: render: the cube-map pass failed (test)"


def _break_the_analyser(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make ``andar_py.glsl.analyze_program`` raise, wherever the device layer took it from."""
    import andar_py.glsl as glsl

    def broken(*a, **k):
        raise ShaderError("shader analyser failed (test)")

    monkeypatch.setattr(glsl, "analyze_program", broken)
    for name, mod in list(sys.modules.items()):
        if name.startswith("andar_py.device") and hasattr(mod, "analyze_program"):
            monkeypatch.setattr(mod, "analyze_program", broken)


def test_a_broken_shader_analyser_is_one_error_line_not_other_numbers(
    monkeypatch, capsys, gl_context
):
    _break_the_analyser(monkeypatch)
    assert main(["bench", "devices", "--device", "xoom"]) == 2
    assert "shader analyser failed (test)" in _one_error_line(capsys)


def test_missing_glslang_is_one_error_line_not_other_numbers(tmp_path):
    # glslang is looked for on PATH and beside sys.executable: hide both
    script = (
        "import sys; sys.executable = '/nonexistent/bin/python'\n"
        "from andar_py.cli import main\n"
        "sys.exit(main(['bench', 'devices', '--device', 'xoom']))\n"
    )
    env = {**os.environ, "PATH": str(tmp_path), "PYTHONPATH": str(REPO)}
    proc = subprocess.run(
        [sys.executable, "-c", script],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 2, proc.stdout
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and "glslang" in lines[0].lower(), proc.stderr


def test_tradeoffs_flags_are_refused_not_ignored(capsys):
    for flag in ("--quick", "--study=depth"):
        assert main(["bench", "devices", flag]) == 2
        assert f"{flag.split('=')[0]} applies to 'andar bench tradeoffs' only" in (
            _one_error_line(capsys)
        )


def test_the_report_folder_is_one_set_and_a_foreign_folder_is_refused_first(
    tmp_path, monkeypatch, capsys, gl_context
):
    out = tmp_path / "report"
    assert main(["bench", "devices", "--device", "xoom", "--out", str(out)]) == 0
    capsys.readouterr()
    names = sorted(p.name for p in out.iterdir())
    assert names == [".andar-output.json", "bench_devices.json", "bench_devices.txt"]
    doc = json.loads((out / "bench_devices.json").read_text())
    assert [r["device"] for r in doc["devices"]] == ["xoom"] * len(EFFECTS)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    import andar_py.bench.devices as devices

    def never(*a, **k):
        raise AssertionError("rendered before checking --out")

    monkeypatch.setattr(devices, "bench_trace", never)
    assert main(["bench", "devices", "--out", str(mine)]) == 2
    line = _one_error_line(capsys)
    assert "not an unchanged previous andar output" in line
    assert (mine / "notes.txt").read_text() == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "report"]


@pytest.mark.parametrize("what", ["devices", "tradeoffs"])
def test_an_empty_out_is_refused_not_taken_for_no_out(what, tmp_path, monkeypatch, capsys):
    import andar_py.bench.devices as devices
    import andar_py.studies._runner as runner

    def never(*a, **k):
        raise AssertionError("worked before checking --out")

    monkeypatch.setattr(devices, "bench_trace", never)
    monkeypatch.setattr(runner, "_module", never)
    monkeypatch.chdir(tmp_path)
    assert main(["bench", what, "--out", ""]) == 2
    assert "output folder is an empty name" in _one_error_line(capsys)
    assert list(tmp_path.iterdir()) == []  # nor the default tradeoffs/ folder
