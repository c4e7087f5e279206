"""``andar track --nv21 WxH`` on raw preview buffers, decoded by android_bridge."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_frame
from andar_py.cli import main as andar_main
from andar_py.data import data_path
from android_bridge import frames


def _track(capsys, *args: str) -> list[dict]:
    rc = andar_main(
        [
            "track",
            *args,
            "--camera",
            str(data_path("camera_para.dat")),
            "--marker",
            f"hiro={data_path('patt.hiro')}:80",
            "--json",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0, out
    return [json.loads(line) for line in out.splitlines() if line.strip()]


@pytest.mark.parametrize("fmt", ["nv21", "yv12"])
def test_raw_buffers_track_like_the_image_they_encode(tmp_path: Path, capsys, fmt: str) -> None:
    image = np.ascontiguousarray(default_frame().image)
    png = tmp_path / "frame.png"
    cv2.imwrite(str(png), image)
    raw = tmp_path / f"frame.{fmt}"
    raw.write_bytes(frames.encode_bgr(image, fmt).tobytes())
    (from_png,) = _track(capsys, str(png))
    (from_raw,) = _track(capsys, str(raw), "--nv21", "640x480", "--yuv-format", fmt)
    assert from_raw["width"] == 640 and from_raw["height"] == 480
    a = np.array(from_png["markers"][0]["corners"])
    b = np.array(from_raw["markers"][0]["corners"])
    assert from_raw["markers"][0]["name"] == "hiro"
    assert np.abs(a - b).max() < 0.5
    assert len(from_raw["markers"][0]["modelview"]) == 16


def test_a_raw_buffer_of_the_wrong_length_fails_with_the_sizes(tmp_path: Path, capsys) -> None:
    raw = tmp_path / "short.nv21"
    raw.write_bytes(bytes(1000))
    rc = andar_main(
        [
            "track",
            str(raw),
            "--nv21",
            "640x480",
            "--camera",
            str(data_path("camera_para.dat")),
            "--marker",
            f"hiro={data_path('patt.hiro')}",
        ]
    )
    err = capsys.readouterr().err
    assert rc == 2
    assert "460800 bytes" in err and "got 1000" in err
