"""``andar bench tradeoffs``: schema of --json, the report folder written as one set, the
arguments checked before the work, SIGTERM and kills mid-write."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import pytest

from andar_py import _atomic
from andar_py.cli import main
from andar_py.errors import ConfigError, FileAccessError, ProfileError
from andar_py.studies import OUTPUT_FILES, STUDY_NAMES, run_tradeoffs

REPO = Path(__file__).resolve().parents[2]


def _number_or_null(x: Any) -> bool:
    return x is None or (isinstance(x, (int, float)) and math.isfinite(x))


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def _previous_report(folder: Path) -> dict[str, str]:
    """A previous report as andar writes one (signed), returning its contents."""
    files = {name: f"previous {name}".encode() for name in OUTPUT_FILES}
    _atomic.write_folder(folder, files, kind="tradeoffs")
    return _contents(folder)


def _contents(folder: Path) -> dict[str, str]:
    return {p.name: p.read_text(errors="replace") for p in sorted(folder.iterdir())}


def test_quick_run_prints_the_documented_json_and_writes_the_report_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], gl_context: Any
) -> None:
    out = tmp_path / "report"
    rc = main(["bench", "tradeoffs", "--quick", "--json", "--out", str(out)])
    stdout, err = capsys.readouterr()
    assert rc == 0, err
    doc = json.loads(stdout)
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
    assert err == ""  # no progress bar with --json (nor when stderr is not a terminal)
    assert sorted(p.name for p in out.iterdir()) == sorted([*OUTPUT_FILES, _atomic.OUTPUT_MARKER])
    for name in OUTPUT_FILES:
        assert (out / name).stat().st_size > 0
    assert _leftovers(tmp_path) == []  # no temporary folder beside the report
    full = json.loads((out / "tradeoffs.json").read_text())
    assert set(full["defaults_on_pareto_front"]) == set(STUDY_NAMES)
    assert full["quick"] is True and full["devices"] == ["droid", "harmony", "xoom"]
    assert "## Are the defaults on the Pareto front?" in (out / "tradeoffs.md").read_text()
    assert (out / "tradeoffs.png").read_bytes().startswith(b"\x89PNG")
    assert b"<svg" in (out / "tradeoffs.svg").read_bytes()[:500]


def test_a_failed_write_leaves_the_whole_previous_report(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, gl_context: Any
) -> None:
    out = tmp_path / "report"
    before = _previous_report(out)
    real = _atomic._write_file

    def failing(path: Any, data: bytes) -> None:
        if str(path).endswith("tradeoffs.json"):
            raise FileAccessError(f"cannot write {str(path)!r}: disk full")
        real(path, data)

    monkeypatch.setattr(_atomic, "_write_file", failing)
    with pytest.raises(FileAccessError, match=r"cannot write .*tradeoffs\.json.*disk full"):
        run_tradeoffs(out, quick=True, studies=["precision"])
    # tradeoffs.md was written before the failure, but into the staging folder: the report
    # is the previous one, whole, never a mix of two runs
    assert _contents(out) == before
    assert _leftovers(tmp_path) == []


def test_the_library_entry_returns_results_and_prints_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], gl_context: Any
) -> None:
    steps: list[str] = []
    run = run_tradeoffs(
        None, quick=True, studies=["precision"], devices=["xoom"], on_step=steps.append
    )
    assert capsys.readouterr() == ("", "")
    assert [r.name for r in run.results] == ["precision"] and run.folder is None
    assert run.devices == ("xoom",) and run.files == ()
    assert steps and all(s.startswith("precision") for s in steps)
    for s in run.results[0].settings:
        assert s.ms_model is not None and set(s.ms_model) == {"xoom"}
    assert run.defaults_on_front()["precision"]["xoom"] is True


@pytest.mark.parametrize(
    ("argv", "error", "message"),
    [
        (["--device", "bogus"], ProfileError, "unknown device profile 'bogus'"),
        (["--study", "nope"], ConfigError, "unknown study 'nope'"),
    ],
)
def test_unknown_devices_and_studies_are_refused_before_any_work(
    argv: list[str], error: type[Exception], message: str, tmp_path: Path, monkeypatch: Any
) -> None:
    import andar_py.studies._runner as runner

    def never(*a: Any, **k: Any) -> None:
        raise AssertionError("a study ran")

    monkeypatch.setattr(runner, "_module", never)
    kwargs: dict[str, Any] = {"studies": ["nope"]} if "--study" in argv else {"devices": ["bogus"]}
    with pytest.raises(error, match=message):
        run_tradeoffs(tmp_path / "r", quick=True, **kwargs)
    assert not (tmp_path / "r").exists()


def test_the_cli_refuses_a_bogus_device_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["bench", "tradeoffs", "--device", "bogus", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "unknown device profile 'bogus'" in err[0]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("flag", [["--fit"], ["--shadows"]])
def test_flags_of_bench_devices_are_refused_not_ignored(
    flag: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["bench", "tradeoffs", *flag]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and f"{flag[0]} applies to 'andar bench devices' only" in err[0]


def _refusals(tmp_path: Path) -> list[tuple[str, str]]:
    (tmp_path / "notes.txt").write_text("my notes\n")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "essay.md").write_text("keep me\n")
    ro = tmp_path / "ro"
    _previous_report(ro)
    ro.chmod(0o555)
    return [
        (".", "it is the current folder, and an output folder is replaced whole"),
        ("..", "it holds the current folder, and an output folder is replaced whole"),
        (str(tmp_path / "notes.txt"), "exists and is not a folder"),
        (str(tmp_path / "mine"), "not an unchanged previous andar output"),
        (str(ro), "is read-only"),
        (str(tmp_path / "notes.txt" / "sub"), "is not a folder"),
    ]


def test_out_is_checked_before_minutes_of_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import andar_py.studies._runner as runner

    def never(*a: Any, **k: Any) -> None:
        raise AssertionError("a study ran")

    monkeypatch.setattr(runner, "_module", never)
    work = tmp_path / "cwd"
    work.mkdir()
    monkeypatch.chdir(work)
    try:
        for out, why in _refusals(tmp_path):
            assert main(["bench", "tradeoffs", "--quick", "--out", out]) == 2, out
            err = capsys.readouterr().err.splitlines()
            assert len(err) == 1 and why in err[0] and "FileAccess" not in err[0], (out, err)
    finally:
        (tmp_path / "ro").chmod(0o755)
    assert (tmp_path / "notes.txt").read_text() == "my notes\n"
    assert (tmp_path / "mine" / "essay.md").read_text() == "keep me\n"
    assert _leftovers(tmp_path) == [] and list(work.iterdir()) == []


def _cli(code: str, tmp_path: Path, *studies: str) -> subprocess.Popen[str]:
    """``andar bench tradeoffs --quick --out report [--study ...]`` in a fresh interpreter in
    ``tmp_path``, after ``code`` (which may patch the library)."""
    script = textwrap.dedent(code) + "\nimport sys\nfrom andar_py.cli import main\n"
    script += "sys.exit(main(sys.argv[1:]))\n"
    env = {**os.environ, "TMPDIR": str(tmp_path / "tmp"), "PYTHONPATH": str(REPO)}
    (tmp_path / "tmp").mkdir()
    argv = ["bench", "tradeoffs", "--quick", "--out", "report"]
    argv += [a for name in studies for a in ("--study", name)]
    return subprocess.Popen(
        [sys.executable, "-c", script, *argv],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


# The studies replaced by one canned result (the write path is under test, not the studies);
# after the second file of the new report is written, the process signals itself.
_KILL_MIDWAY = """
import os, signal
from andar_py import _atomic
from andar_py.studies import Setting, StudyResult, _runner
_canned = StudyResult("precision", "k", "Canned", "deg", "ref", "t",
                      (Setting("a", 1.0, "deg", 2.0, default=True),))
_runner.run_studies = lambda *a, **k: (_canned,)
_real, _n = _atomic._write_file, [0]
def _write(path, data):
    _real(path, data)
    _n[0] += 1
    if _n[0] == 2:
        os.kill(os.getpid(), signal.{sig})
_atomic._write_file = _write
"""


def test_sigterm_between_two_files_leaves_the_previous_report_and_no_temporary_files(
    tmp_path: Path,
) -> None:
    before = _previous_report(tmp_path / "report")
    proc = _cli(_KILL_MIDWAY.format(sig="SIGTERM"), tmp_path, "precision")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "Traceback" not in err
    assert _contents(tmp_path / "report") == before
    assert _leftovers(tmp_path) == []
    assert list((tmp_path / "tmp").iterdir()) == []  # no glslang scratch folders either


def test_a_kill_between_two_files_cannot_mix_two_runs(tmp_path: Path) -> None:
    before = _previous_report(tmp_path / "report")
    proc = _cli(_KILL_MIDWAY.format(sig="SIGKILL"), tmp_path, "precision")
    proc.communicate(timeout=300)
    assert proc.returncode == -signal.SIGKILL
    # nothing can clean up after SIGKILL, but the staging folder is beside the report, not in it
    assert _contents(tmp_path / "report") == before


# Says when the studies start (so the signal lands in them, not in the imports).
_ANNOUNCE_START = """
from pathlib import Path
from andar_py.studies import _runner
_real = _runner.run_studies
def _announced(*a, **k):
    Path("started").touch()
    return _real(*a, **k)
_runner.run_studies = _announced
"""


def test_sigterm_during_the_studies_leaves_no_temporary_files(tmp_path: Path) -> None:
    import time

    proc = _cli(_ANNOUNCE_START, tmp_path)  # every study: half a minute or more of work
    deadline = time.monotonic() + 120.0
    while not (tmp_path / "started").exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "the studies never started"
        time.sleep(0.05)
    time.sleep(1.5)  # into the shader compilation (glslang) and the first renders
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "Traceback" not in err
    assert _leftovers(tmp_path) == [] and not (tmp_path / "report").exists()
    assert list((tmp_path / "tmp").iterdir()) == []


_CANNED_WITH_STEPS = """
from andar_py.studies import Setting, StudyResult, _runner
_canned = StudyResult("precision", "k", "Canned", "deg", "ref", "t",
                      (Setting("a", 1.0, "deg", 2.0, default=True),))
def _run(names, *, quick, devices, on_step):
    for label in ("precision: render", "precision: fp32"):
        on_step(label)
    return (_canned,)
_runner.run_studies = _run
"""


def _on_a_terminal(tmp_path: Path, *extra: str) -> tuple[int, str, str]:
    """Run the canned tradeoffs with stderr on a pseudo-terminal; (status, stdout, terminal)."""
    import fcntl
    import pty
    import struct
    import termios

    script = textwrap.dedent(_CANNED_WITH_STEPS) + (
        "import sys\nfrom andar_py.cli import main\nsys.exit(main(sys.argv[1:]))\n"
    )
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # rows, cols
    argv = ["bench", "tradeoffs", "--quick", "--study", "precision", "--out", "report", *extra]
    proc = subprocess.Popen(
        [sys.executable, "-c", script, *argv],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPO)},
        stdout=subprocess.PIPE,
        stderr=slave,
        text=True,
    )
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:  # the terminal closed with the process
            break
        if not data:
            break
        chunks.append(data)
    out, _ = proc.communicate(timeout=300)
    os.close(master)
    return proc.returncode, out, b"".join(chunks).decode("utf-8", "replace")


def test_the_progress_bar_is_tqdm_on_a_terminal_stderr_and_off_with_json(tmp_path: Path) -> None:
    code, out, terminal = _on_a_terminal(tmp_path)
    assert code == 0, terminal
    assert "tradeoffs:" in terminal and "step" in terminal  # tqdm's "desc: n/total [.. step/s]"
    assert "precision: fp32" in terminal  # the last step's label
    assert "wrote report/tradeoffs.md" in out and "tradeoffs:" not in out
    code, out, terminal = _on_a_terminal(tmp_path, "--json")
    assert code == 0 and json.loads(out)["studies"][0]["name"] == "precision"
    assert terminal == ""


def test_a_report_folder_whose_name_is_not_utf8_is_written_and_named_printably(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import andar_py.studies._runner as runner
    from andar_py.studies import Setting, StudyResult

    canned = StudyResult(
        "precision", "k", "Canned", "deg", "ref", "t", (Setting("a", 1.0, "deg", 2.0),)
    )
    monkeypatch.setattr(runner, "run_studies", lambda *a, **k: (canned,))
    out = tmp_path / os.fsdecode(b"caf\xe9")
    run = run_tradeoffs(out, quick=True, studies=["precision"])
    assert run.folder == out and all(p.stat().st_size > 0 for p in run.files)
    assert f"--out {tmp_path}/caf\\xe9`" in (out / "tradeoffs.md").read_text(encoding="utf-8")
