"""No lost or half-written output: every file the CLI writes is renamed into place.

For each writer (``andar render`` PNGs, ``andar demo`` folders, ``andar bench`` results,
``andar bundle`` folders, and the library's own ``save`` methods) a first run produces the
"previous" output; then a second run is made to fail midway — ``os.fsync`` or ``os.replace``
raising, the PNG encoder failing, or the process killed — and the previous output must be
byte-for-byte intact with no temporary file or folder left beside it (a SIGKILL cannot clean
up, so there only a hidden ``.*.tmp`` may remain, never a partial file under the final name).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

import andar_py._io as aio
from andar_py.camera import CameraParams
from andar_py.cli import main
from andar_py.data import data_path
from andar_py.device import TraceBuilder
from andar_py.errors import AndarError, FileAccessError
from andar_py.tracking import Pattern


def snapshot(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` (relative path → bytes), hidden ones included."""
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def leftovers(folder: Path) -> list[str]:
    """Temporary names the atomic writers use (``.<name>.*.tmp``, ``.<name>.old.<pid>``)."""
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


class Boom(OSError):
    """The injected failure (an OSError, like a full disk)."""


def fail_on_call(n: int, real):
    """A stand-in for ``real`` that raises :class:`Boom` on its ``n``-th call (1-based)."""
    calls = {"n": 0}

    def fake(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == n:
            raise Boom(28, "No space left on device (injected)")
        return real(*args, **kwargs)

    return fake


def run_failing(argv: list[str]) -> None:
    """Run the CLI expecting the injected failure: an exception, or a non-zero exit."""
    try:
        code = main(argv)
    except (OSError, cv2.error):
        return
    except AndarError as exc:  # main turns these into exit 2; reaching here means it did not
        raise AssertionError(f"AndarError escaped main: {exc}") from exc
    assert code != 0, "the command reported success although a write failed"


@pytest.fixture
def scene_and_frame(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(
        "objects:\n"
        "  - {name: ball, marker: hiro, mesh: {primitive: sphere, radius: 30, segments: 12,"
        " rings: 6}, material: {type: diffuse}}\n"
    )
    frame = tmp_path / "frame.png"
    cv2.imwrite(str(frame), np.full((120, 160, 3), 90, np.uint8))
    return scene, frame


def _render_argv(scene: Path, frame: Path, out: Path) -> list[str]:
    return ["render", str(scene), "--frame", str(frame), "--out", str(out), "--device", "desktop"]


# --------------------------------------------------------------------------- andar render


@pytest.mark.parametrize("where", ["fsync", "replace", "encoder"])
def test_render_png_survives_a_failed_rewrite(where, scene_and_frame, tmp_path, monkeypatch):
    scene, frame = scene_and_frame
    out_dir = tmp_path / "out"
    out = out_dir / "render.png"
    assert main(_render_argv(scene, frame, out)) == 0
    before = snapshot(out_dir)
    assert cv2.imread(str(out)) is not None
    if where == "fsync":
        monkeypatch.setattr(aio.os, "fsync", fail_on_call(1, os.fsync))
    elif where == "replace":
        monkeypatch.setattr(aio.os, "replace", fail_on_call(1, os.replace))
    else:
        monkeypatch.setattr(cv2, "imencode", lambda *a, **k: (False, None))
    cv2.imwrite(str(frame), np.full((120, 160, 3), 200, np.uint8))  # new input, new output
    run_failing(_render_argv(scene, frame, out))
    assert snapshot(out_dir) == before
    assert leftovers(out_dir) == []


def test_render_writes_through_a_temporary_name(scene_and_frame, tmp_path, monkeypatch):
    scene, frame = scene_and_frame
    out = tmp_path / "o" / "r.png"
    renames: list[tuple[str, str]] = []
    real_replace = os.replace

    def spy(src, dst):
        renames.append((str(src), str(dst)))
        return real_replace(src, dst)

    monkeypatch.setattr(aio.os, "replace", spy)
    assert main(_render_argv(scene, frame, out)) == 0
    assert [d for _, d in renames] == [str(out)]
    assert Path(renames[0][0]).parent == out.parent and Path(renames[0][0]).name.startswith(".")


def _kill_script(out: Path, scene: Path, frame: Path) -> str:
    # the child blocks inside the atomic write (after the bytes, before the rename)
    return (
        "import os, sys, time\n"
        "import andar_py._io as aio\n"
        "def slow(fd):\n"
        "    print('WRITING', flush=True)\n"
        "    time.sleep(60)\n"
        "aio.os.fsync = slow\n"
        "from andar_py.cli import main\n"
        f"sys.exit(main({_render_argv(scene, frame, out)!r}))\n"
    )


@pytest.mark.parametrize(
    "sig", [signal.SIGKILL, signal.SIGINT, signal.SIGTERM], ids=["SIGKILL", "SIGINT", "SIGTERM"]
)
def test_render_png_survives_the_process_being_killed_mid_write(sig, scene_and_frame, tmp_path):
    scene, frame = scene_and_frame
    out_dir = tmp_path / "out"
    out = out_dir / "render.png"
    assert main(_render_argv(scene, frame, out)) == 0
    before = snapshot(out_dir)
    proc = subprocess.Popen(
        [sys.executable, "-c", _kill_script(out, scene, frame)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline()  # blocks until the child is inside the write
        assert line.strip() == "WRITING", proc.stderr.read()
        proc.send_signal(sig)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    after = snapshot(out_dir)
    assert after["render.png"] == before["render.png"], "the previous PNG was damaged"
    if sig in (signal.SIGINT, signal.SIGTERM):
        # both unwind like KeyboardInterrupt: exit 128 + signal, nothing left behind
        assert proc.returncode == 128 + sig, proc.stderr.read()
        assert after == before and leftovers(out_dir) == []
    else:
        # nothing can clean up after SIGKILL: only a hidden temporary file may remain
        extra = set(after) - set(before)
        assert all(name.startswith(".render.png.") and name.endswith(".tmp") for name in extra)


# --------------------------------------------------------------------------- andar demo


@pytest.fixture(scope="module")
def demo_output(tmp_path_factory) -> Path:
    """One real ``andar demo`` run (the slow part, ~6 s), copied by each test that needs it."""
    out = tmp_path_factory.mktemp("demo") / "demo"
    assert main(["demo", "--device", "xoom", "--out", str(out)]) == 0
    assert any(p.suffix == ".png" for p in out.iterdir())
    return out


def _prepare(demo_output: Path, tmp_path: Path) -> tuple[Path, dict[str, bytes]]:
    out = tmp_path / "demo"
    shutil.copytree(demo_output, out)
    return out, snapshot(out)


def _break_png_encoding(monkeypatch, nth: int, how: str) -> None:
    """Make the ``nth`` PNG encode fail, however the writer encodes (cv2.imencode for
    write_png_atomic, cv2.imwrite for a direct write): by raising, or by reporting failure
    the way OpenCV does (a False flag)."""
    for name in ("imencode", "imwrite"):
        real = getattr(cv2, name)
        calls = {"n": 0}

        def fake(*args, _real=real, _calls=calls, _name=name, **kwargs):
            _calls["n"] += 1
            if _calls["n"] == nth:
                if how == "raise":
                    raise cv2.error("injected encoder failure")
                return (False, None) if _name == "imencode" else False
            return _real(*args, **kwargs)

        monkeypatch.setattr(cv2, name, fake)


@pytest.mark.parametrize("how", ["raise", "report"])
@pytest.mark.parametrize("nth", [1, 3])
def test_demo_folder_survives_an_encoder_failure_midway(
    nth, how, demo_output, tmp_path, monkeypatch
):
    out, before = _prepare(demo_output, tmp_path)
    _break_png_encoding(monkeypatch, nth, how)
    run_failing(["demo", "--device", "xoom", "--out", str(out)])
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_demo_folder_survives_a_failed_final_rename(demo_output, tmp_path, monkeypatch):
    out, before = _prepare(demo_output, tmp_path)
    # atomic_dir: first replace moves the old folder aside, second puts the new one in place
    monkeypatch.setattr(aio.os, "replace", fail_on_call(2, os.replace))
    run_failing(["demo", "--device", "xoom", "--out", str(out)])
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


# --------------------------------------------------------------------------- andar bench


@pytest.mark.parametrize("nth", [1, 2])
def test_bench_results_survive_a_failed_rewrite(nth, tmp_path, monkeypatch):
    out = tmp_path / "bench"
    argv = ["bench", "devices", "--out", str(out)]
    assert main(argv) == 0
    before = snapshot(out)
    assert before, "bench wrote nothing"
    monkeypatch.setattr(aio.os, "fsync", fail_on_call(nth, os.fsync))
    run_failing(argv)
    after = snapshot(out)
    # the report folder is replaced as one set: the failed rewrite leaves the previous one whole
    assert after == before
    assert leftovers(tmp_path) == [] and leftovers(out) == [".andar-output.json"]


# --------------------------------------------------------------------------- andar bundle


@pytest.mark.parametrize("nth", [1, 4])
def test_bundle_folder_survives_a_failed_write_midway(nth, tmp_path, monkeypatch):
    out = tmp_path / "bundle"
    argv = ["bundle", "--device", "xoom", "--out", str(out)]
    assert main(argv) == 0
    before = snapshot(out)
    monkeypatch.setattr(aio.os, "fsync", fail_on_call(nth, os.fsync))
    run_failing(argv)
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


# --------------------------------------------------------------------------- library writers


def _camera_save(p: Path, variant: int) -> None:
    cam = CameraParams.from_fov(640 + 2 * variant, 480, 60.0)
    cam.save(p)


def _pattern_save(p: Path, variant: int) -> None:
    pat = Pattern.load(data_path("patt.hiro" if variant == 0 else "patt.kanji"))
    pat.save(p)


def _trace_save(p: Path, variant: int) -> None:
    b = TraceBuilder(meta={"size": (64, 64)})
    b.draw("reflection", fragments=100 + variant, cycles_per_fragment=4.0)
    b.build().save(p)


@pytest.mark.parametrize(
    "writer, name",
    [
        (_camera_save, "camera.dat"),
        (_camera_save, "camera.yaml"),
        (_camera_save, "camera.json"),
        (_pattern_save, "marker.patt"),
        (_trace_save, "trace.json"),
    ],
)
@pytest.mark.parametrize("where", ["fsync", "replace"])
def test_library_save_keeps_the_previous_file_when_the_write_fails(
    writer, name, where, tmp_path, monkeypatch
):
    p = tmp_path / name
    writer(p, 0)
    before = snapshot(tmp_path)
    monkeypatch.setattr(aio.os, where, fail_on_call(1, getattr(os, where)))
    # the writer turns the OSError into a FileAccessError naming the file and the reason
    with pytest.raises(FileAccessError, match=r"cannot write .*No space left"):
        writer(p, 1)
    assert snapshot(tmp_path) == before
    assert leftovers(tmp_path) == []


def test_atomic_outputs_get_the_permissions_a_plain_write_would(tmp_path):
    old = os.umask(0o022)
    try:
        aio.write_bytes_atomic(tmp_path / "f.bin", b"x")
        with aio.atomic_dir(tmp_path / "d") as d:
            (d / "inner.txt").write_text("y")
    finally:
        os.umask(old)
    assert (tmp_path / "f.bin").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "d").stat().st_mode & 0o777 == 0o755


# --------------------------------------------------------------------------- static guard

_WRITE_METHODS = {"write_text", "write_bytes", "imwrite", "tofile", "savez", "savetxt", "copyfile"}
_WRITE_FUNCS = {("json", "dump"), ("np", "save"), ("numpy", "save"), ("os", "rename")}
_SOURCE_ROOTS = ("andar_py", "android_bridge", "glsl_es")


def _writes_in(path: Path) -> list[str]:
    import ast

    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        where = f"{path}:{node.lineno}"
        if isinstance(f, ast.Attribute):
            base = f.value.id if isinstance(f.value, ast.Name) else None
            if f.attr in _WRITE_METHODS or (base, f.attr) in _WRITE_FUNCS:
                found.append(f"{where} {f.attr}()")
                continue
        is_open = (isinstance(f, ast.Name) and f.id == "open") or (
            isinstance(f, ast.Attribute) and f.attr == "open"
        )
        if is_open:
            modes = [a for a in node.args[1:2]] + [
                k.value for k in node.keywords if k.arg == "mode"
            ]
            if isinstance(f, ast.Attribute) and node.args:  # Path.open(mode)
                modes = [node.args[0], *modes]
            for m in modes:
                if isinstance(m, ast.Constant) and isinstance(m.value, str):
                    if set(m.value) & set("wax+"):
                        found.append(f"{where} open(..., {m.value!r})")
    return found


def test_no_library_or_cli_code_writes_a_file_except_through_the_atomic_helpers():
    repo = Path(__file__).resolve().parents[1]
    offenders = []
    for root in _SOURCE_ROOTS:
        for path in sorted((repo / root).rglob("*.py")):
            if path.name in ("_io.py", "_atomic.py") and path.parent.name == "andar_py":
                continue  # the atomic helpers themselves
            offenders += _writes_in(path)
    assert offenders == [], "writes that bypass andar_py._io:\n" + "\n".join(offenders)


# --------------------------------------------------------------------------- not a folder


@pytest.mark.parametrize(
    "argv",
    [
        pytest.param(["demo", "--device", "xoom", "--out", "{out}"], id="demo"),
        pytest.param(["bundle", "--device", "xoom", "--out", "{out}"], id="bundle"),
        pytest.param(["bench", "devices", "--out", "{out}"], id="bench"),
    ],
)
def test_folder_outputs_never_replace_a_regular_file(argv, tmp_path, capsys):
    # `--out notes.txt` by mistake must not turn the user's file into an output folder
    target = tmp_path / "notes.txt"
    target.write_text("my notes\n")
    code = main([a.format(out=target) for a in argv])
    err = capsys.readouterr().err
    assert code == 2, f"exit {code}"
    assert len(err.splitlines()) == 1 and "notes.txt" in err, err
    assert target.is_file() and target.read_text() == "my notes\n"
    assert leftovers(tmp_path) == []


# --------------------------------------------------------------------------- stop signals


def _bundle_kill_script(out: Path, nth_write: int) -> str:
    # the child blocks inside its nth file write (after the bytes, before the rename), with the
    # validator's glslang scratch folder already made
    return (
        "import os, sys, time\n"
        "import andar_py._atomic as atomic\n"
        "real, calls = os.fsync, []\n"
        "def slow(fd):\n"
        "    calls.append(fd)\n"
        f"    if len(calls) == {nth_write}:\n"
        "        print('WRITING', flush=True)\n"
        "        time.sleep(60)\n"
        "    return real(fd)\n"
        "atomic.os.fsync = slow\n"
        "from andar_py.cli import main\n"
        f"sys.exit(main(['bundle', '--device', 'xoom', '--out', {str(out)!r}]))\n"
    )


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
@pytest.mark.parametrize("nth_write", [1, 12])
def test_a_stop_signal_mid_bundle_leaves_the_previous_bundle_and_no_scratch(
    sig, nth_write, tmp_path
):
    out = tmp_path / "work" / "bundle"
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    assert main(["bundle", "--device", "xoom", "--out", str(out)]) == 0
    before = snapshot(out)
    proc = subprocess.Popen(
        [sys.executable, "-c", _bundle_kill_script(out, nth_write)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "TMPDIR": str(scratch)},
    )
    try:
        line = proc.stdout.readline()
        assert line.strip() == "WRITING", proc.stderr.read()
        assert any(p.name.startswith("andar-glslang-") for p in scratch.iterdir())
        proc.send_signal(sig)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    err = proc.stderr.read()
    assert proc.returncode == 128 + sig, err
    assert err == f"andar: stopped by {signal.Signals(sig).name}\n"
    assert snapshot(out) == before
    assert leftovers(out.parent) == [] and list(scratch.iterdir()) == []


# --------------------------------------------------------------------------- destinations


def _work_must_not_start(monkeypatch) -> None:
    """Fail the test if demo or bundle start their work (rendering, validating)."""
    import andar_py.glsl.validate as validate
    import andar_py.render as render

    def started(*args, **kwargs):
        raise AssertionError("the work started before the destination was checked")

    monkeypatch.setattr(render, "Renderer", started)
    monkeypatch.setattr(validate, "resolve_profile", started)


_FOLDER_COMMANDS = {
    "demo": (["demo", "--device", "xoom", "--out"], "summary.json"),
    "bundle": (["bundle", "--device", "xoom", "--out"], "manifest.json"),
}


@pytest.mark.parametrize("cmd", sorted(_FOLDER_COMMANDS))
def test_a_user_folder_holding_the_outputs_file_name_is_refused_before_any_work(
    cmd, tmp_path, monkeypatch, capsys
):
    argv, name = _FOLDER_COMMANDS[cmd]
    user = tmp_path / "my-app"
    user.mkdir()
    (user / name).write_text('{"name": "my web app"}\n')
    (user / "index.html").write_text("<html>years of work</html>\n")
    before = snapshot(user)
    _work_must_not_start(monkeypatch)
    assert main([*argv, str(user)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "refusing to replace" in err and "my-app" in err, err
    assert snapshot(user) == before and leftovers(tmp_path) == []


@pytest.mark.parametrize("cmd", sorted(_FOLDER_COMMANDS))
@pytest.mark.parametrize("given", [".", "..", "./"])
def test_the_current_folder_as_out_is_refused_before_any_work(
    cmd, given, tmp_path, monkeypatch, capsys
):
    work = tmp_path / "work"
    work.mkdir()
    (work / "notes.txt").write_text("mine\n")
    monkeypatch.chdir(work)
    _work_must_not_start(monkeypatch)
    argv, _ = _FOLDER_COMMANDS[cmd]
    assert main([*argv, given]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "current folder" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["work"]
    assert sorted(p.name for p in work.iterdir()) == ["notes.txt"]


def test_a_linked_out_replaces_the_linked_bundle_and_keeps_the_link(tmp_path):
    real = tmp_path / "sdcard" / "bundle"
    assert main(["bundle", "--device", "xoom", "--out", str(real)]) == 0
    link = tmp_path / "out"
    link.symlink_to(real)
    assert main(["bundle", "--device", "droid", "--out", str(link)]) == 0
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert json.loads((real / "manifest.json").read_text())["device"] == "droid"
    assert leftovers(tmp_path) == [] and leftovers(real.parent) == []


def test_a_read_only_previous_bundle_is_refused_before_any_work(tmp_path, monkeypatch, capsys):
    out = tmp_path / "bundle"
    assert main(["bundle", "--device", "xoom", "--out", str(out)]) == 0
    before = snapshot(out)
    out.chmod(0o555)
    try:
        _work_must_not_start(monkeypatch)
        assert main(["bundle", "--device", "xoom", "--out", str(out)]) == 2
    finally:
        out.chmod(0o755)
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "read-only" in err, err
    assert snapshot(out) == before and leftovers(tmp_path) == []


def test_a_previous_demo_output_is_replaced_and_an_edited_one_is_kept(demo_output, tmp_path):
    out, before = _prepare(demo_output, tmp_path)
    assert main(["demo", "--device", "xoom", "--out", str(out)]) == 0
    assert set(snapshot(out)) == set(before) and leftovers(tmp_path) == []
    (out / "summary.txt").write_text("my own notes on the run\n")
    edited = snapshot(out)
    assert main(["demo", "--device", "xoom", "--out", str(out)]) == 2
    assert snapshot(out) == edited
