"""``andar track``: JSON lines, inputs (files, folders, videos), errors exit 2."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_frame
from andar_py.cli import main
from andar_py.data import data_path
from andar_py.errors import FormatError


@pytest.fixture
def frames(tmp_path: Path) -> Path:
    d = tmp_path / "frames"
    d.mkdir()
    img = np.array(default_frame().image)
    cv2.imwrite(str(d / "a.png"), img)
    cv2.imwrite(str(d / "b.png"), np.full_like(img, 128))
    return d


def _args(*extra: str | bytes) -> list:
    return [
        "track",
        *extra,
        "--camera",
        str(data_path("camera_para.dat")),
        "--marker",
        f"hiro={data_path('patt.hiro')}:80",
    ]


def test_json_lines_one_per_frame_with_the_contract_keys(frames: Path, capsys) -> None:
    assert main([*_args(str(frames)), "--json"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    objs = [json.loads(line) for line in lines]
    assert [Path(o["frame"]).name for o in objs] == ["a.png", "b.png"]
    a, b = objs
    assert (a["width"], a["height"]) == (640, 480) and a["ms"] > 0
    (m,) = a["markers"]
    assert m["name"] == "hiro" and len(m["modelview"]) == 16 and m["confidence"] > 0.7
    np.testing.assert_allclose(m["corners"], default_frame().corners, atol=0.5)
    assert b["markers"] == []


def test_video_frames_are_tracked(tmp_path: Path, capsys) -> None:
    path = tmp_path / "clip.avi"
    vw = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 5, (640, 480))
    if not vw.isOpened():  # pragma: no cover - codec missing
        pytest.fail("OpenCV cannot write MJPG AVI here")
    for _ in range(3):
        vw.write(np.array(default_frame().image))
    vw.release()
    assert main([*_args(str(path)), "--json", "--estimator", "ippe"]) == 0
    objs = [json.loads(x) for x in capsys.readouterr().out.strip().splitlines()]
    assert [o["frame"].rsplit("#", 1)[1] for o in objs] == ["0", "1", "2"]
    assert all(o["markers"] and o["markers"][0]["name"] == "hiro" for o in objs)


def test_other_frame_sizes_use_a_resized_camera(tmp_path: Path, capsys) -> None:
    img = cv2.resize(np.array(default_frame().image), (320, 240), interpolation=cv2.INTER_AREA)
    cv2.imwrite(str(tmp_path / "small.png"), img)
    assert main([*_args(str(tmp_path / "small.png")), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["width"] == 320 and obj["markers"][0]["name"] == "hiro"


def test_plain_output_names_each_frame(frames: Path, capsys) -> None:
    assert main(_args(str(frames / "a.png"))) == 0
    out = capsys.readouterr().out
    assert "a.png: 640x480" in out and "hiro (confidence" in out


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--marker", "broken"], "must be NAME=PATT"),
        (["--marker", "x=nope.patt"], "cannot read pattern file"),
        (["--threshold", "mean"], "threshold must be"),
        (["--marker", "k=" + str(data_path("patt.kanji")) + ":-5"], "size must be > 0"),
        (["--nv21", "641x480"], "even positive sizes"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(frames: Path, capsys, extra, match) -> None:
    assert main([*_args(str(frames / "a.png")), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and match in err


def test_missing_frame_and_bad_estimator_exit_2(tmp_path: Path, capsys) -> None:
    assert main(_args(str(tmp_path / "none.png"))) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main([*_args(str(tmp_path)), "--estimator", "pnp"]) == 2


def test_an_empty_name_and_a_pipe_are_refused_as_frames(tmp_path: Path, capsys) -> None:
    # "" is not the current folder, and a pipe is never opened (reading it would block).
    assert main(_args("")) == 2
    assert "frame is an empty name" in capsys.readouterr().err
    fifo = tmp_path / "frames.fifo"
    os.mkfifo(fifo)
    assert main(_args(str(fifo))) == 2
    assert "frames.fifo' is neither a file nor a folder" in capsys.readouterr().err


def test_unreadable_image_is_a_format_error(tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not a png")
    assert main([*_args(str(bad)), "--json"]) == 2
    out = json.loads(capsys.readouterr().out)
    assert out["error"]["type"] == "FormatError"
    assert "cannot read" in out["error"]["message"] and "bad.png" in out["error"]["message"]


def test_unreadable_and_empty_videos_are_format_errors_naming_the_file(
    tmp_path: Path, capsys
) -> None:
    broken = tmp_path / "broken.mp4"
    broken.write_bytes(b"not a video")
    assert main(_args(str(broken))) == 2
    assert "cannot open video" in capsys.readouterr().err
    empty = tmp_path / "empty.avi"
    cv2.VideoWriter(str(empty), cv2.VideoWriter_fourcc(*"MJPG"), 5, (64, 48)).release()
    assert main(_args(str(empty))) == 2
    err = capsys.readouterr().err
    assert "empty.avi" in err and "no readable frames" in err


def test_a_video_without_a_video_suffix_is_still_read(tmp_path: Path, capsys) -> None:
    avi = tmp_path / "clip.avi"
    vw = cv2.VideoWriter(str(avi), cv2.VideoWriter_fourcc(*"MJPG"), 5, (64, 48))
    for _ in range(2):
        vw.write(np.zeros((48, 64, 3), np.uint8))
    vw.release()
    path = avi.rename(tmp_path / "clip.bin")
    assert main([*_args(str(path)), "--json"]) == 0
    objs = [json.loads(x) for x in capsys.readouterr().out.strip().splitlines()]
    assert [o["frame"].rsplit("#", 1)[1] for o in objs] == ["0", "1"]


def test_raw_buffers_go_through_the_registered_decoder(tmp_path: Path, capsys) -> None:
    gray = cv2.cvtColor(np.array(default_frame().image), cv2.COLOR_BGR2GRAY)
    raw = tmp_path / "frame.nv21"
    raw.write_bytes(gray.tobytes() + bytes([128]) * (640 * 240))
    # android_bridge installs with andar_py and registers the decoder: it must be found
    code = main([*_args(str(raw)), "--nv21", "640x480", "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    obj = json.loads(out.out)
    assert obj["markers"] and obj["markers"][0]["name"] == "hiro"


def test_raw_buffers_without_a_registered_decoder_are_a_config_error_naming_android_bridge(
    tmp_path: Path, capsys, monkeypatch
) -> None:
    import andar_py.commands.track as track

    monkeypatch.setattr(track, "entry_points", lambda group: [])
    raw = tmp_path / "frame.nv21"
    raw.write_bytes(bytes(640 * 480 * 3 // 2))
    assert main([*_args(str(raw)), "--nv21", "640x480"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "android_bridge" in err


# ---------------------------------------------------------------------- faults, in a process
def _andar() -> list[str]:
    exe = Path(sys.executable).with_name("andar")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "andar_py.cli"]


def _run(*argv: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*_andar(), *argv],
        capture_output=True,
        timeout=timeout,
        env={**os.environ, "PYTHONFAULTHANDLER": "1"},
    )


def _latin1(folder: Path, name: str) -> bytes:
    return os.fsencode(folder) + b"/" + name.encode("latin-1")


def _track_args(*frames: str | bytes) -> list:
    return [*_args(*frames), "--json"]


def _write_video(path: bytes | str, n: int = 3) -> None:
    tmp = Path(os.fsdecode(path)).with_name("tmp_clip.avi")
    vw = cv2.VideoWriter(str(tmp), cv2.VideoWriter_fourcc(*"MJPG"), 5, (640, 480))
    for _ in range(n):
        vw.write(np.array(default_frame().image))
    vw.release()
    os.rename(tmp, path)


def test_non_utf8_names_are_tracked_as_file_folder_and_video(tmp_path: Path) -> None:
    folder = tmp_path / "frames"
    folder.mkdir()
    img = _latin1(folder, "café.png")
    cv2.imencode(".png", np.array(default_frame().image))[1].tofile(os.fsdecode(img))
    video = _latin1(tmp_path, "café.avi")
    _write_video(video)
    for target in (img, os.fsencode(folder), video):
        proc = subprocess.run(
            [*map(os.fsencode, _andar()), *map(os.fsencode, _track_args(target))],
            capture_output=True,
            timeout=120,
        )
        assert proc.returncode == 0, (target, proc.stderr)
        objs = [json.loads(x) for x in proc.stdout.decode().splitlines()]
        assert objs and all(o["markers"][0]["name"] == "hiro" for o in objs)
        assert all("caf\\xe9" in o["frame"] for o in objs)
        assert proc.stderr == b""


def test_render_reads_a_frame_with_a_non_utf8_name(tmp_path: Path) -> None:
    img = _latin1(tmp_path, "café.png")
    cv2.imencode(".png", np.array(default_frame().image))[1].tofile(os.fsdecode(img))
    scene_yaml = tmp_path / "s.yaml"
    scene_yaml.write_text(
        "objects:\n  - {name: b, marker: hiro, mesh: {primitive: cube, size: 20},"
        " material: {type: diffuse}}\n"
    )
    proc = subprocess.run(
        [
            *map(os.fsencode, _andar()),
            b"render",
            os.fsencode(scene_yaml),
            b"--frame",
            img,
            b"--out",
            os.fsencode(tmp_path / "out.png"),
        ],
        capture_output=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "out.png").exists()


def _huge_jpeg(path: Path) -> Path:
    data = cv2.imencode(".jpg", np.zeros((48, 64, 3), np.uint8))[1].tobytes()
    i = data.index(b"\xff\xc0")
    path.write_bytes(data[: i + 5] + struct.pack(">HH", 20000, 20000) + data[i + 9 :])
    return path


def test_a_jpeg_declaring_20000x20000_is_refused_by_track_and_render(tmp_path: Path) -> None:
    big = _huge_jpeg(tmp_path / "big.jpg")
    proc = _run(*_track_args(str(big)))
    err = proc.stderr.decode()
    assert proc.returncode == 2 and err.count("\n") == 1
    assert "big.jpg" in err and "MAX_FRAME_SIDE_PX" in err
    scene = tmp_path / "s.yaml"
    scene.write_text("objects: []\n")
    proc = _run("render", str(scene), "--frame", str(big), "--out", str(tmp_path / "o.png"))
    err = proc.stderr.decode()
    assert proc.returncode == 2 and err.count("\n") == 1
    assert "big.jpg" in err and "MAX_FRAME_SIDE_PX" in err
    assert not (tmp_path / "o.png").exists()


def test_a_camera_claiming_65536x65536_is_refused_naming_the_limit(tmp_path: Path) -> None:
    cam = tmp_path / "cam.yaml"
    cam.write_text(
        "width: 65536\nheight: 65536\nK: [[50000, 0, 32767.5], [0, 50000, 32767.5], [0, 0, 1]]\n"
        "dist: [0, 0, 0, 0, 0]\n"
    )
    img = tmp_path / "a.png"
    cv2.imwrite(str(img), np.array(default_frame().image))
    args = _track_args(str(img))
    args[args.index("--camera") + 1] = str(cam)
    proc = _run(*args, timeout=60)
    err = proc.stderr.decode()
    assert proc.returncode == 2 and err.count("\n") == 1
    assert "65536x65536" in err and "MAX_FRAME_SIDE_PX" in err


def test_only_trackers_for_the_frames_sizes_are_built(frames: Path, monkeypatch, capsys) -> None:
    import andar_py.tracking as tracking

    built: list[tuple[int, int]] = []
    real = tracking.Tracker

    class Recording(real):  # type: ignore[misc, valid-type]
        def __init__(self, camera, *a, **k):
            built.append((int(camera.width), int(camera.height)))
            super().__init__(camera, *a, **k)

    monkeypatch.setattr(tracking, "Tracker", Recording)
    big_camera = Path(__file__).parent / "fixtures/artoolkit/artoolkitx/camera_para.dat"
    args = [*_args(str(frames / "a.png")), "--json"]
    args[args.index("--camera") + 1] = str(big_camera)  # a 1280x1024 camera, 640x480 frames
    assert main(args) == 0
    assert built == [(640, 480)]
    assert json.loads(capsys.readouterr().out)["markers"][0]["name"] == "hiro"


@pytest.mark.parametrize("size", ["1e200", "1e308", "inf", "0.01"])
def test_absurd_marker_sizes_exit_2_and_never_reach_the_json(frames: Path, size: str) -> None:
    args = _track_args(str(frames / "a.png"))
    args[-2] = f"hiro={data_path('patt.hiro')}:{size}"
    proc = _run(*args)
    err = proc.stderr.decode()
    assert proc.returncode == 2 and err.count("\n") == 1 and "_MARKER_SIZE_MM" in err
    out = json.loads(proc.stdout)  # --json errors are JSON too, and finite
    assert out["error"]["type"] == "ConfigError" and "Infinity" not in proc.stdout.decode()


def test_a_folder_of_raw_buffers_is_tracked_with_nv21(tmp_path: Path, capsys) -> None:
    gray = cv2.cvtColor(np.array(default_frame().image), cv2.COLOR_BGR2GRAY)
    raw = tmp_path / "raw"
    raw.mkdir()
    for k in range(2):
        (raw / f"f{k}.nv21").write_bytes(gray.tobytes() + bytes([128]) * (640 * 240))
    (raw / "notes.txt").write_text("not a buffer")
    assert main([*_args(str(raw)), "--nv21", "640x480", "--json"]) == 0
    objs = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [Path(o["frame"]).name for o in objs] == ["f0.nv21", "f1.nv21"]
    assert all(o["markers"][0]["name"] == "hiro" for o in objs)
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main([*_args(str(empty)), "--nv21", "640x480"]) == 2
    assert "holds no raw buffers (.nv21" in capsys.readouterr().err


def test_track_and_render_accept_and_refuse_the_same_float_tiffs(tmp_path: Path, capsys) -> None:
    from andar_py.commands.render import load_frame

    img = np.array(default_frame().image)
    good, bad = tmp_path / "good.tif", tmp_path / "bad.tif"
    cv2.imwrite(str(good), img.astype(np.float32) / 255.0)
    cv2.imwrite(str(bad), img.astype(np.float32))
    assert main([*_args(str(good)), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["markers"][0]["name"] == "hiro"
    np.testing.assert_array_equal(load_frame(good), img)
    assert main([*_args(str(bad))]) == 2
    err_track = capsys.readouterr().err.strip()
    with pytest.raises(FormatError) as exc:
        load_frame(bad)
    assert str(exc.value) in err_track and "must lie in 0..1" in err_track


def test_corrupt_png_and_broken_mp4_give_exactly_one_stderr_line(tmp_path: Path) -> None:
    data = bytearray(cv2.imencode(".png", np.array(default_frame().image))[1].tobytes())
    data[40] ^= 0xFF
    (tmp_path / "bad.png").write_bytes(bytes(data))
    (tmp_path / "broken.mp4").write_bytes(os.urandom(300))
    for name, what in (("bad.png", "corrupt PNG"), ("broken.mp4", "cannot open video")):
        proc = _run(*_track_args(str(tmp_path / name))[:-1])
        err = proc.stderr.decode()
        assert proc.returncode == 2, err
        assert err.count("\n") == 1 and what in err and name in err, err


def test_a_video_run_ends_with_its_frames_per_second(tmp_path: Path, capsys) -> None:
    path = tmp_path / "clip.avi"
    _write_video(str(path), n=4)
    assert main(_args(str(path))) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith("4 frames in ") and "frames per second" in last


def test_long_videos_show_a_progress_bar_on_a_terminal(tmp_path: Path, monkeypatch) -> None:
    import io

    from andar_py.commands import track

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    path = tmp_path / "clip.avi"
    _write_video(str(path), n=4)  # 0.8 s at 5 fps
    for min_s, shown in ((5.0, False), (0.5, True)):
        term = Terminal()
        monkeypatch.setattr(sys, "stderr", term)
        monkeypatch.setattr(track, "PROGRESS_MIN_S", min_s)
        assert main([*_args(str(path)), "--json"]) == 0
        assert ("/4 [" in term.getvalue()) is shown, term.getvalue()  # "n/4 [elapsed<eta"


def test_render_refuses_an_empty_frame_name_and_a_folder_as_its_frame(tmp_path: Path) -> None:
    from andar_py.commands.render import load_frame
    from andar_py.errors import ConfigError

    with pytest.raises(ConfigError, match="frame is an empty name"):
        load_frame("")
    with pytest.raises(FormatError, match=r"frame '.*': not a regular file"):
        load_frame(tmp_path)
    with pytest.raises(FormatError, match=r"frame '.*none\.png': no such file"):
        load_frame(tmp_path / "none.png")


def test_a_video_that_cannot_be_opened_names_its_file_in_the_json_error(
    tmp_path: Path, capsys
) -> None:
    broken = tmp_path / "broken.mp4"
    broken.write_bytes(b"not a video")
    assert main([*_args(str(broken)), "--json"]) == 2
    err = json.loads(capsys.readouterr().out)["error"]
    assert err["type"] == "FormatError" and Path(err["path"]).name == "broken.mp4"
