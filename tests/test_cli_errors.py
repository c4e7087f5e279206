"""Every ``andar`` subcommand rejects missing, unknown and invalid arguments the same way.

Contract (andar_py/cli.py): exit status 2 and exactly one line on stderr that names the
problem; with ``--json`` also ``{"error": {"type": ..., "message": ...}}`` as the one line on
stdout. Most cases go through :func:`andar_py.cli.main` in-process (fast); a few run the
installed ``andar`` script as a subprocess to check the real entry point.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.cli import main
from andar_py.data import data_path

CAMERA = str(data_path("camera_para.dat"))
HIRO = str(data_path("patt.hiro"))


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, str]:
    d = tmp_path_factory.mktemp("cli")
    img = d / "frame.png"
    cv2.imwrite(str(img), np.full((48, 64, 3), 127, np.uint8))
    scene = d / "scene.yaml"
    scene.write_text("objects: []\n")
    bad_scene = d / "bad_scene.yaml"
    bad_scene.write_text("objects: [{material: {type: glass}}]\n")
    bad_cam = d / "bad_camera.dat"
    bad_cam.write_bytes(b"\0" * 17)
    bad_patt = d / "bad.patt"
    bad_patt.write_text("1 2 3\n")
    bad_frag = d / "bad.frag"
    bad_frag.write_text('#version 100\n#include "nope.glsl"\nvoid main() {}\n')
    not_a_dir = d / "plain_file"
    not_a_dir.write_text("x")
    return {
        "img": str(img),
        "scene": str(scene),
        "bad_scene": str(bad_scene),
        "bad_cam": str(bad_cam),
        "bad_patt": str(bad_patt),
        "bad_frag": str(bad_frag),
        "missing": str(d / "missing.png"),
        "missing_yaml": str(d / "missing.yaml"),
        "not_a_dir": str(not_a_dir),
        "dir": str(d),
    }


# (id, argv with {placeholders}, substring the message must contain)
CASES = [
    # the dispatcher
    ("no-command", [], "COMMAND"),
    ("unknown-command", ["frobnicate"], "frobnicate"),
    # argparse reports the missing COMMAND before the unknown flag
    ("unknown-top-flag", ["--frobnicate"], "COMMAND"),
    # demo
    ("demo-unknown-flag", ["demo", "--frobnicate"], "--frobnicate"),
    ("demo-unknown-device", ["demo", "--device", "nosuchphone", "--out", "{dir}/d"], "nosuchphone"),
    ("demo-bad-mode", ["demo", "--mode", "lenient"], "lenient"),
    ("demo-device-missing-value", ["demo", "--device"], "--device"),
    # track
    ("track-no-args", ["track"], "required"),
    ("track-missing-camera", ["track", "{img}", "--marker", f"hiro={HIRO}"], "--camera"),
    ("track-missing-marker", ["track", "{img}", "--camera", CAMERA], "--marker"),
    (
        "track-missing-frame",
        ["track", "{missing}", "--camera", CAMERA, "--marker", f"hiro={HIRO}"],
        "missing.png",
    ),
    (
        "track-missing-camera-file",
        ["track", "{img}", "--camera", "{missing_yaml}", "--marker", f"hiro={HIRO}"],
        "missing.yaml",
    ),
    (
        "track-bad-camera-file",
        ["track", "{img}", "--camera", "{bad_cam}", "--marker", f"hiro={HIRO}"],
        "bad_camera.dat",
    ),
    ("track-bad-marker-spec", ["track", "{img}", "--camera", CAMERA, "--marker", "hiro"], "hiro"),
    (
        "track-bad-marker-size",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}:big"],
        "big",
    ),
    (
        "track-negative-marker-size",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}:-80"],
        "-80",
    ),
    (
        "track-bad-pattern-file",
        ["track", "{img}", "--camera", CAMERA, "--marker", "hiro={bad_patt}"],
        "bad.patt",
    ),
    (
        "track-bad-estimator",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--estimator", "guess"],
        "guess",
    ),
    (
        "track-bad-threshold",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--threshold", "300"],
        "300",
    ),
    (
        "track-bad-nv21-size",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--nv21", "axb"],
        "axb",
    ),
    (
        "track-nv21-wrong-length",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--nv21", "640x480"],
        "640x480",
    ),
    (
        "track-nv21-odd-size",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--nv21", "641x480"],
        "641",
    ),
    (
        "track-nv21-zero-size",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--nv21", "0x0"],
        "0x0",
    ),
    (
        "track-bad-yuv-format",
        ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={HIRO}", "--yuv-format", "rgb"],
        "rgb",
    ),
    # render
    ("render-no-args", ["render"], "required"),
    ("render-missing-frame-flag", ["render", "{scene}", "--out", "{dir}/r.png"], "--frame"),
    ("render-missing-out", ["render", "{scene}", "--frame", "{img}"], "--out"),
    (
        "render-missing-scene",
        ["render", "{missing_yaml}", "--frame", "{img}", "--out", "{dir}/r.png"],
        "missing.yaml",
    ),
    (
        "render-bad-scene",
        ["render", "{bad_scene}", "--frame", "{img}", "--out", "{dir}/r.png"],
        "bad_scene.yaml",
    ),
    (
        "render-missing-frame",
        ["render", "{scene}", "--frame", "{missing}", "--out", "{dir}/r.png"],
        "missing.png",
    ),
    (
        "render-unknown-device",
        [
            "render",
            "{scene}",
            "--frame",
            "{img}",
            "--out",
            "{dir}/r.png",
            "--device",
            "nosuchphone",
        ],
        "nosuchphone",
    ),
    (
        "render-bad-mode",
        ["render", "{scene}", "--frame", "{img}", "--out", "{dir}/r.png", "--mode", "lenient"],
        "lenient",
    ),
    (
        "render-bad-camera",
        ["render", "{scene}", "--frame", "{img}", "--out", "{dir}/r.png", "--camera", "{bad_cam}"],
        "bad_camera.dat",
    ),
    # validate
    ("validate-unknown-device", ["validate", "--device", "nosuchphone"], "nosuchphone"),
    ("validate-missing-shader", ["validate", "{dir}/nope.frag"], "nope.frag"),
    ("validate-bad-define", ["validate", "--define", "1BAD=2"], "1BAD"),
    ("validate-unknown-flag", ["validate", "--frobnicate"], "--frobnicate"),
    # bench
    ("bench-unknown-mode", ["bench", "sideways"], "sideways"),
    ("bench-unknown-device", ["bench", "devices", "--device", "nosuchphone"], "nosuchphone"),
    ("bench-unknown-flag", ["bench", "devices", "--frobnicate"], "--frobnicate"),
    # devices
    ("devices-unknown-profile", ["devices", "nosuchphone"], "nosuchphone"),
    ("devices-extra-argument", ["devices", "xoom", "droid"], "droid"),
    ("devices-bad-profile-file", ["devices", "{bad_scene}"], "bad_scene.yaml"),
    # bundle
    ("bundle-no-args", ["bundle"], "required"),
    ("bundle-missing-out", ["bundle", "--device", "xoom"], "--out"),
    (
        "bundle-unknown-device",
        ["bundle", "--device", "nosuchphone", "--out", "{dir}/b"],
        "nosuchphone",
    ),
    (
        "bundle-missing-scene",
        ["bundle", "--device", "xoom", "--out", "{dir}/b", "--scene", "{missing_yaml}"],
        "missing.yaml",
    ),
    (
        "bundle-bad-camera",
        ["bundle", "--device", "xoom", "--out", "{dir}/b", "--camera", "{bad_cam}"],
        "bad_camera.dat",
    ),
]


def _argv(template: list[str], files: dict[str, str]) -> list[str]:
    return [a.format(**files) for a in template]


def _with_json(argv: list[str]) -> list[str]:
    # --json belongs to the subcommand (the dispatcher adds it to each); put it right after
    return (
        [argv[0], "--json", *argv[1:]]
        if argv and not argv[0].startswith("-")
        else ["--json", *argv]
    )


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("case_id, template, needle", CASES, ids=[c[0] for c in CASES])
def test_bad_arguments_exit_2_with_one_stderr_line_naming_the_problem(
    case_id, template, needle, files, capsys
):
    code, _out, err = _run(_argv(template, files), capsys)
    assert code == 2, f"exit {code}; stderr {err!r}"
    lines = err.splitlines()
    assert len(lines) == 1, f"stderr is not one line: {err!r}"
    assert lines[0].startswith("andar"), lines[0]
    assert needle in lines[0], f"{needle!r} not named in {lines[0]!r}"
    assert "Traceback" not in err


@pytest.mark.parametrize("case_id, template, needle", CASES, ids=[c[0] for c in CASES])
def test_bad_arguments_with_json_print_one_error_object_on_stdout(
    case_id, template, needle, files, capsys
):
    code, out, err = _run(_with_json(_argv(template, files)), capsys)
    assert code == 2, f"exit {code}; stderr {err!r}"
    assert len(err.splitlines()) == 1, err
    lines = out.splitlines()
    assert len(lines) == 1, f"stdout is not one JSON line: {out!r}"
    obj = json.loads(lines[0])
    assert set(obj) == {"error"} and {"type", "message"} <= set(obj["error"])
    assert set(obj["error"]) <= {
        "type",
        "message",
        "path",
        "key",
        "value",
        "rule",
        "call",
        "profile",
    }
    for field in set(obj["error"]) - {"type", "message"}:
        assert isinstance(obj["error"][field], str) and obj["error"][field], obj
    assert isinstance(obj["error"]["type"], str) and obj["error"]["type"]
    assert needle in obj["error"]["message"], obj


def test_usage_error_with_json_prints_error_object_via_main(capsys):
    code, out, _ = _run(["--json"], capsys)
    assert code == 2
    assert json.loads(out)["error"]["type"] == "UsageError"


def test_andar_errors_report_the_exception_type_in_json(files, capsys):
    code, out, _ = _run(["devices", "--json", "nosuchphone"], capsys)
    assert code == 2
    assert json.loads(out)["error"]["type"] == "ProfileError"


def test_help_exits_0_for_every_subcommand(capsys):
    for cmd in ("demo", "track", "render", "validate", "bench", "devices", "bundle"):
        assert main([cmd, "--help"]) == 0, cmd
        out, err = capsys.readouterr()
        assert f"andar {cmd}" in out and not err


# --------------------------------------------------------------------------- real script


def _andar() -> list[str]:
    exe = Path(sys.executable).with_name("andar")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "andar_py.cli"]


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["track", "--json", "nothing.png"], "--camera"),
        (["devices", "--json", "nosuchphone"], "nosuchphone"),
        (["frobnicate"], "frobnicate"),
    ],
)
def test_the_andar_script_exits_2_with_one_line_and_json(argv, needle, tmp_path):
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.run(
        [*_andar(), *argv], capture_output=True, text=True, timeout=120, cwd=tmp_path, env=env
    )
    assert proc.returncode == 2, proc
    assert len(proc.stderr.splitlines()) == 1 and needle in proc.stderr, proc.stderr
    if "--json" in argv:
        obj = json.loads(proc.stdout.strip())
        assert needle in obj["error"]["message"]
    else:
        assert proc.stdout == ""


@pytest.mark.parametrize("sep", ["\n", "\r", "\x0b", "\x0c", "\x85", "\u2028"], ids=repr)
def test_error_line_stays_one_line_whatever_the_argument_holds(sep, capsys):
    # argparse quotes nothing: an unrecognised argument is printed as typed
    code = main(["devices", "xoom", f"extra{sep}argument"])
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.splitlines()) == 1, repr(err)


@pytest.mark.parametrize("name", ["x" * 300, CAMERA], ids=["over-long-name", "binary-file"])
def test_devices_with_an_unreadable_profile_name_exits_2_with_one_line(name, capsys):
    code = main(["devices", "--json", name])
    out, err = capsys.readouterr()
    assert code == 2 and len(err.splitlines()) == 1
    assert json.loads(out)["error"]["type"] == "ProfileError"


_LONG = "y" * 300  # longer than NAME_MAX (255): every probe of it is ENAMETOOLONG


@pytest.mark.parametrize(
    "template, needle",
    [
        pytest.param(
            ["track", f"{_LONG}.png", "--camera", CAMERA, "--marker", f"hiro={HIRO}"],
            "yyyy",
            id="track-over-long-frame",
        ),
        pytest.param(
            ["track", "{img}", "--camera", f"{_LONG}.dat", "--marker", f"hiro={HIRO}"],
            "yyyy",
            id="track-over-long-camera",
        ),
        pytest.param(
            ["track", "{img}", "--camera", CAMERA, "--marker", f"hiro={_LONG}.patt"],
            "yyyy",
            id="track-over-long-pattern",
        ),
        pytest.param(
            ["render", f"{_LONG}.yaml", "--frame", "{img}", "--out", "{dir}/r.png"],
            "yyyy",
            id="render-over-long-scene",
        ),
        pytest.param(
            ["render", "{scene}", "--frame", f"{_LONG}.png", "--out", "{dir}/r.png"],
            "yyyy",
            id="render-over-long-frame",
        ),
        pytest.param(
            ["render", "{scene}", "--frame", "{img}", "--out", "{dir}/" + _LONG + ".png"],
            "yyyy",
            id="render-over-long-out",
        ),
        pytest.param(["validate", f"{_LONG}.frag"], "yyyy", id="validate-over-long"),
        pytest.param(["devices", _LONG], "yyyy", id="devices-over-long"),
        pytest.param(
            ["bench", "devices", "--device", _LONG],
            "yyyy",
            id="bench-over-long-device",
        ),
        pytest.param(
            ["bundle", "--device", "xoom", "--out", "{dir}/b", "--scene", f"{_LONG}.yaml"],
            "yyyy",
            id="bundle-over-long-scene",
        ),
    ],
)
def test_unreadable_names_exit_2_with_one_line(template, needle, files, capsys):
    code, _out, err = _run(_argv(template, files), capsys)
    assert code == 2, f"exit {code}; stderr {err!r}"
    assert len(err.splitlines()) == 1 and needle in err, err


def test_a_frame_that_is_no_image_gives_one_stderr_line_at_the_fd_level(capfd):
    code = main(["track", CAMERA, "--camera", CAMERA, "--marker", f"hiro={HIRO}"])
    err = capfd.readouterr().err
    assert code == 2
    assert len(err.splitlines()) == 1, err


# --------------------------------------------------------------------------- process-wide settings


def _run_script(argv, cwd, **env) -> subprocess.CompletedProcess:
    full_env = {**os.environ, "PYTHONWARNINGS": "ignore", **env}
    for name in [k for k, v in env.items() if v is None]:
        full_env.pop(name)
    return subprocess.run(
        [*_andar(), *argv], capture_output=True, timeout=120, cwd=cwd, env=full_env
    )


_ASCII_LOCALES = {
    "PYTHONIOENCODING=ascii": {"PYTHONIOENCODING": "ascii"},
    # the C locale without Python's UTF-8 coercion: stdout is really ASCII
    "LC_ALL=C": {
        "LC_ALL": "C",
        "PYTHONCOERCECLOCALE": "0",
        "PYTHONUTF8": "0",
        "PYTHONIOENCODING": None,
    },
}


@pytest.fixture(scope="module")
def non_ascii_frame(tmp_path_factory) -> Path:
    from andar_py.bench import default_frame

    d = tmp_path_factory.mktemp("non-ascii")
    frame = d / "caf\u00e9_\u30de\u30fc\u30ab\u30fc.png"
    cv2.imwrite(str(frame), default_frame().image)
    return frame


def test_output_never_fails_on_the_stream_encoding(non_ascii_frame):
    # a name the encoding cannot hold is printed as escapes, not a UnicodeEncodeError
    env = _ASCII_LOCALES["PYTHONIOENCODING=ascii"]
    argv = ["track", non_ascii_frame.name, "--camera", CAMERA, "--marker", f"hiro={HIRO}"]
    proc = _run_script(argv, non_ascii_frame.parent, **env)
    assert proc.returncode == 0, proc.stderr.decode()
    assert proc.stdout.decode("ascii").startswith("caf\\xe9_\\u30de"), proc.stdout
    assert proc.stderr == b""


@pytest.mark.parametrize("locale", sorted(_ASCII_LOCALES))
@pytest.mark.parametrize(
    "argv",
    [
        ["track", "nicht-da-\u00fc.png", "--camera", CAMERA, "--marker", f"hiro={HIRO}"],
        ["devices", "--json", "\u00e9cran"],
        ["bundle", "--device", "r\u00e9el", "--out", "b\u00fcndel"],
    ],
    ids=["track-missing-frame", "devices-json", "bundle-unknown-device"],
)
def test_errors_naming_non_ascii_values_are_one_line_under_ascii_locales(locale, argv, tmp_path):
    proc = _run_script(argv, tmp_path, **_ASCII_LOCALES[locale])
    err = proc.stderr.decode("ascii")  # nothing but ASCII reaches an ASCII stream
    assert proc.returncode == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    if "--json" in argv:  # (under LC_ALL=C the name arrives as surrogate escapes)
        assert "cran'" in json.loads(proc.stdout)["error"]["message"]
    assert list(tmp_path.iterdir()) == []


def test_native_libraries_print_nothing_before_the_error(tmp_path):
    from andar_py.bench import default_frame

    ok, png = cv2.imencode(".png", default_frame().image)
    assert ok
    (tmp_path / "truncated.png").write_bytes(png.tobytes()[:3000])
    (tmp_path / "broken.mp4").write_bytes(b"\x00\x00\x00\x18ftypmp42" + bytes(range(256)) * 4)
    scene = tmp_path / "scene.yaml"
    scene.write_text("objects: []\n")
    cv2.imwrite(str(tmp_path / "frame.png"), np.full((48, 64, 3), 127, np.uint8))
    cases = [
        (["track", "truncated.png", "--camera", CAMERA, "--marker", f"hiro={HIRO}"], {}),
        (["track", "broken.mp4", "--camera", CAMERA, "--marker", f"hiro={HIRO}"], {}),
        # Mesa's libEGL warns about a driver it cannot load, then the context fails
        (
            ["render", "scene.yaml", "--frame", "frame.png", "--out", "r.png"],
            {"GALLIUM_DRIVER": "bogus"},
        ),
    ]
    for argv, env in cases:
        clean = {k: None for k in ("OPENCV_LOG_LEVEL", "OPENCV_FFMPEG_LOGLEVEL", "EGL_LOG_LEVEL")}
        proc = _run_script(argv, tmp_path, **clean, **env)
        err = proc.stderr.decode()
        assert proc.returncode == 2, (argv, err)
        assert len(err.splitlines()) == 1 and err.startswith(f"andar {argv[0]}: error"), err


def test_a_log_level_the_user_set_is_kept(tmp_path):
    from andar_py.cli import NATIVE_LOG_LEVELS, _quiet_native_logging

    saved = {k: os.environ.get(k) for k in NATIVE_LOG_LEVELS}
    try:
        os.environ["EGL_LOG_LEVEL"] = "debug"
        os.environ.pop("OPENCV_FFMPEG_LOGLEVEL", None)
        _quiet_native_logging()
        assert os.environ["EGL_LOG_LEVEL"] == "debug"
        assert os.environ["OPENCV_FFMPEG_LOGLEVEL"] == NATIVE_LOG_LEVELS["OPENCV_FFMPEG_LOGLEVEL"]
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def test_main_restores_the_callers_signal_handlers_and_streams(capsys):
    import signal

    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    errors = (sys.stdout.errors, sys.stderr.errors)
    assert main(["devices", "--json"]) == 0
    capsys.readouterr()
    assert {s: signal.getsignal(s) for s in before} == before
    assert (sys.stdout.errors, sys.stderr.errors) == errors


def test_running_out_of_memory_is_one_line(monkeypatch, capsys):
    import andar_py.commands.devices as devices

    def exhausted(args):
        raise MemoryError("Unable to allocate 12.0 GiB")

    monkeypatch.setattr(devices, "run", exhausted)
    assert main(["devices", "--json"]) == 2
    out, err = capsys.readouterr()
    assert err == "andar devices: error: out of memory (Unable to allocate 12.0 GiB)\n"
    assert json.loads(out)["error"]["type"] == "MemoryError"


def test_an_os_error_reports_its_path_as_a_field(monkeypatch, capsys):
    import andar_py.commands.devices as devices

    def unreadable(args):
        raise PermissionError(13, "Permission denied", "/srv/profiles/x.yaml")

    monkeypatch.setattr(devices, "run", unreadable)
    assert main(["devices", "--json"]) == 2
    out, err = capsys.readouterr()
    assert json.loads(out)["error"]["path"] == "/srv/profiles/x.yaml"
    assert err == "andar devices: error: '/srv/profiles/x.yaml': Permission denied\n"


def test_a_refused_output_folder_reports_its_path_as_a_field(tmp_path, capsys):
    user = tmp_path / "webapp"
    user.mkdir()
    (user / "manifest.json").write_text("{}\n")
    assert main(["bundle", "--json", "--device", "xoom", "--out", str(user)]) == 2
    error = json.loads(capsys.readouterr().out)["error"]
    assert error["type"] == "FileAccessError" and error["path"] == str(user)


@pytest.mark.parametrize(
    ("filename", "shown"),
    [(b"/srv/caf\xe9.yaml", r"'/srv/caf\\xe9.yaml'"), (5, "'5'")],
    ids=["latin1-bytes", "file-descriptor"],
)
def test_an_os_error_names_any_file_printably(monkeypatch, capsys, filename, shown):
    import andar_py.commands.devices as devices

    def failing(args):
        raise OSError(9, "Bad file descriptor", filename)

    monkeypatch.setattr(devices, "run", failing)
    assert main(["devices"]) == 2
    assert capsys.readouterr().err == f"andar devices: error: {shown}: Bad file descriptor\n"


def test_a_yaml_value_python_cannot_convert_is_one_error_line(tmp_path, capsys):
    profile = tmp_path / "phone.yaml"
    profile.write_text("name: phone\nlimits:\n  max_texture_size: 1" + "0" * 5000 + "\n")
    assert main(["devices", str(profile)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "phone.yaml:3: cannot read the value" in err, err
