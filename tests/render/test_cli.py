"""``andar render`` and ``andar demo`` end to end (each makes its own EGL context)."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_frame
from andar_py.cli import main

SCENE = """
render: {cube_face: 64}
objects:
  - name: glass
    mesh: {primitive: sphere, radius: 25}
    transform: {translate: [0, 0, 25]}
    material: {type: refraction, fresnel: true}
"""


@pytest.fixture
def frame_png(tmp_path: Path) -> Path:
    p = tmp_path / "frame.png"
    cv2.imwrite(str(p), default_frame().image)
    return p


def test_render_tracks_renders_and_reports_json(tmp_path, frame_png, capsys, gl):
    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE)
    out = tmp_path / "out.png"
    rc = main(
        [
            "render",
            str(scene),
            "--frame",
            str(frame_png),
            "--out",
            str(out),
            "--json",
            "--device",
            "droid",
        ]
    )
    assert rc == 0
    report = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert report["passes"] == [
        "ssbb[hiro]",
        "cube_map[hiro]",
        "refraction_back[glass]",
        "refraction_depth[glass]",
        "background",
        "refraction[glass]",
    ]
    assert report["fragments"] > 0 and report["trace_events"] > 10
    assert set(report["cost"]) == {"droid", "harmony", "xoom"}
    assert all(c["fps"] > 0 and c["ms"] > 0 for c in report["cost"].values())
    img = cv2.imread(str(out))
    assert img.shape == (480, 640, 3)
    assert np.abs(img.astype(int) - default_frame().image.astype(int)).mean() > 1.0


def test_render_errors_are_one_line_and_exit_2(tmp_path, frame_png, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: [{mesh: {primitive: cube}, material: {type: shiny}}]\n")
    rc = main(["render", str(bad), "--frame", str(frame_png), "--out", str(tmp_path / "o.png")])
    err = capsys.readouterr().err
    assert rc == 2 and "objects[0].material.type" in err and err.count("\n") == 1
    good = tmp_path / "good.yaml"
    good.write_text(SCENE)
    rc = main(["render", str(good), "--frame", str(tmp_path / "none.png"), "--out", "o.png"])
    assert rc == 2 and "none.png" in capsys.readouterr().err


def test_render_strict_mode_reports_the_violation(tmp_path, frame_png, capsys):
    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE.replace("cube_face: 64", "cube_face: 64, depth: texture"))
    rc = main(
        [
            "render",
            str(scene),
            "--frame",
            str(frame_png),
            "--out",
            str(tmp_path / "o.png"),
            "--device",
            "harmony",
            "--mode",
            "strict",
            "--json",
        ]
    )
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert rc == 2 and out["error"]["type"] == "ProfileViolation"
    assert "depth_texture" in out["error"]["message"]


def test_demo_writes_every_scene_and_a_summary(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    for name in ("reflective_sphere", "refractive_sphere", "mixed", "frame"):
        assert (out / f"{name}.png").is_file() and str(out / f"{name}.png") in printed
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == {"reflective_sphere", "refractive_sphere", "mixed"}
    assert "cube_map[hiro]" in summary["reflective_sphere"]["passes"]
    assert "refraction[glass_ball]" in summary["mixed"]["passes"]
    assert summary["mixed"]["markers"] == ["hiro"]
    assert (out / "summary.txt").read_text().count("FPS") >= 9
    from andar_py.scene import Scene

    assert [o.name for o in Scene.load(out / "mixed.yaml").objects] == [
        "chrome_ball",
        "glass_ball",
        "red_cube",
    ]


def test_render_takes_markers_and_a_camera_from_the_command_line(tmp_path, frame_png, capsys):
    from andar_py.data import data_path

    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE.replace("- name: glass", "- name: glass\n    marker: mine"))
    scene.write_text(
        "markers: {mine: {pattern: patt.kanji}}\n" + scene.read_text()
    )  # declared as kanji; the command line says it is the Hiro pattern
    out = tmp_path / "o.png"
    rc = main(
        [
            "render",
            str(scene),
            "--frame",
            str(frame_png),
            "--out",
            str(out),
            "--json",
            "--marker",
            f"mine={data_path('patt.hiro')}:80",
            "--camera",
            str(data_path("camera_para.dat")),
        ]
    )
    report = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert rc == 0 and "mine" in report["markers"] and "refraction[glass]" in report["passes"]
