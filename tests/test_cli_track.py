"""``andar track``: JSON lines, inputs (files, folders, videos), errors exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_frame
from andar_py.cli import main
from andar_py.data import data_path


@pytest.fixture
def frames(tmp_path: Path) -> Path:
    d = tmp_path / "frames"
    d.mkdir()
    img = np.array(default_frame().image)
    cv2.imwrite(str(d / "a.png"), img)
    cv2.imwrite(str(d / "b.png"), np.full_like(img, 128))
    return d


def _args(*extra: str) -> list[str]:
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
    code = main([*_args(str(raw)), "--nv21", "640x480", "--json"])
    out = capsys.readouterr()
    if code == 0:
        obj = json.loads(out.out)
        assert obj["markers"] and obj["markers"][0]["name"] == "hiro"
    else:  # no decoder installed: a clear configuration error naming android_bridge
        assert code == 2 and "android_bridge" in out.err
