"""``andar bundle``: validated per-device shaders, profile, camera, patterns, hashed manifest."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from andar_py._io import OUTPUT_MARKER
from andar_py.camera import CameraParams
from andar_py.cli import main as andar_main
from andar_py.data import data_path
from andar_py.errors import ConfigError, FormatError, SceneError, ShaderError
from andar_py.glsl.validate import validate_shader
from andar_py.tracking import Pattern
from android_bridge.bundle import MarkerEntry, build_bundle, parse_marker_arg, verify_bundle

VERT = """#version 100
attribute vec4 a_position;
void main() { gl_Position = a_position; }
"""
# highp in a fragment shader without the GL_FRAGMENT_PRECISION_HIGH guard: fails on Tegra 2
# (no fragment highp), compiles on the SGX530.
FRAG_HIGHP = """#version 100
precision highp float;
uniform vec4 u_color;
void main() { gl_FragColor = u_color; }
"""


@pytest.fixture(scope="module")
def droid_bundle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bundles") / "droid"
    build_bundle(out, "droid", markers=["hiro=" + str(data_path("patt.hiro")) + ":80"])
    return out


def _manifest(root: Path) -> dict:
    return json.loads((root / "manifest.json").read_text())


def _bad_programs(tmp_path: Path) -> Path:
    (tmp_path / "plain.vert").write_text(VERT)
    (tmp_path / "highp.frag").write_text(FRAG_HIGHP)
    path = tmp_path / "programs.yaml"
    path.write_text(
        "programs:\n  flat:\n    vertex: plain.vert\n    fragment: highp.frag\n"
        "    variants:\n      - defines: {}\n"
    )
    return path


def test_manifest_lists_every_file_with_a_matching_sha256(droid_bundle: Path) -> None:
    manifest = _manifest(droid_bundle)
    assert manifest["format"] == "andar-bundle" and manifest["device"] == "droid"
    listed = {f["path"]: f for f in manifest["files"]}
    on_disk = {
        p.relative_to(droid_bundle).as_posix() for p in droid_bundle.rglob("*") if p.is_file()
    }
    # the output marker signs the folder, manifest included, so the manifest cannot list it
    assert on_disk - {"manifest.json", OUTPUT_MARKER} == set(listed)
    for rel, f in listed.items():
        data = (droid_bundle / rel).read_bytes()
        assert hashlib.sha256(data).hexdigest() == f["sha256"] and len(data) == f["size"]
    assert verify_bundle(droid_bundle) == manifest


def test_bundle_holds_each_applicable_variant_resolved_and_validated(droid_bundle: Path) -> None:
    shaders = json.loads((droid_bundle / "shaders.json").read_text())["programs"]
    validation = json.loads((droid_bundle / "validation.json").read_text())
    assert validation["ok"] is True and validation["device"] == "droid"
    applicable = [r for r in validation["results"] if r["applicable"]]
    assert applicable and all(r["ok"] for r in applicable)
    bg = shaders["background"]["variants"]
    assert set(bg) == {"default", "camera_yuv", "camera_yuv-chroma_vu"}
    assert bg["camera_yuv-chroma_vu"]["defines"] == {"CAMERA_YUV": "1", "CHROMA_VU": "1"}
    for prog in shaders.values():
        for v in prog["variants"].values():
            for stage in ("vertex", "fragment"):
                text = (droid_bundle / v[stage]).read_text()
                assert text.startswith("#version 100\n")
                assert "#include" not in text
                for name, value in v["defines"].items():
                    assert f"#define {name} {value}\n" in text
    # The resolved file is valid GLSL ES on its own, for this device.
    frag = droid_bundle / bg["camera_yuv-chroma_vu"]["fragment"]
    assert validate_shader(frag, device="droid").ok


def test_variants_needing_a_missing_extension_are_skipped_and_listed(droid_bundle: Path) -> None:
    profile = json.loads((droid_bundle / "device.json").read_text())
    shaders = json.loads((droid_bundle / "shaders.json").read_text())["programs"]
    skipped = shaders["refraction"]["skipped"]
    if "GL_OES_depth_texture" in profile["extensions"]:
        assert skipped == []
    else:
        assert skipped and all(s["missing"] == ["GL_OES_depth_texture"] for s in skipped)
        assert not any("depth_texture" in v for v in shaders["refraction"]["variants"])
    assert "path" not in profile and profile["name"] == "droid"


def test_camera_and_patterns_round_trip(droid_bundle: Path) -> None:
    original = CameraParams.load(data_path("camera_para.dat"))
    assert CameraParams.load(droid_bundle / "camera" / "camera.json") == original
    assert CameraParams.load(droid_bundle / "camera" / "camera_para_v1.dat") == original
    v4 = CameraParams.load(droid_bundle / "camera" / "camera_para.dat")
    np.testing.assert_allclose(v4.K, original.K)
    markers = json.loads((droid_bundle / "markers.json").read_text())["markers"]
    assert markers == [
        {"name": "hiro", "pattern": "patterns/hiro.patt", "size_mm": 80.0, "resolution": 16}
    ]
    shipped = Pattern.load(droid_bundle / "patterns" / "hiro.patt")
    np.testing.assert_array_equal(shipped.data, Pattern.load(data_path("patt.hiro")).data)


def test_the_same_inputs_give_a_byte_identical_bundle(droid_bundle: Path, tmp_path: Path) -> None:
    again = tmp_path / "again"
    build_bundle(again, "droid", markers={"hiro": data_path("patt.hiro")})
    assert _manifest(again) == _manifest(droid_bundle)


def test_a_failing_shader_refuses_and_leaves_the_previous_bundle_intact(tmp_path: Path) -> None:
    out = tmp_path / "out"
    build_bundle(out, "harmony")
    before = _manifest(out)
    programs = _bad_programs(tmp_path)
    with pytest.raises(
        ShaderError,
        match=r"bundle for device 'harmony' refused: 1 shader variant\(s\) fail validation: "
        r"flat \[default\]: highp\.frag:2: ",
    ):
        build_bundle(out, "harmony", programs=programs)
    assert _manifest(out) == before
    verify_bundle(out)
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".out")]
    assert leftovers == []
    # The same shader is fine where the device has fragment highp.
    report = build_bundle(tmp_path / "droid", "droid", programs=programs)
    assert report.variants == 1 and (tmp_path / "droid" / "shaders/flat/default.frag").is_file()


def test_a_failing_shader_leaves_no_folder_when_there_was_none(tmp_path: Path) -> None:
    with pytest.raises(ShaderError, match="refused"):
        build_bundle(tmp_path / "new", "harmony", programs=_bad_programs(tmp_path))
    assert not (tmp_path / "new").exists()


def test_verify_names_a_tampered_a_missing_and_an_unlisted_file(tmp_path: Path) -> None:
    out = tmp_path / "b"
    build_bundle(out, "xoom")
    (out / "patterns" / "hiro.patt").write_text("0\n")
    (out / "device.json").unlink()
    (out / "notes.txt").write_text("extra")
    with pytest.raises(FormatError) as info:
        verify_bundle(out)
    msg = str(info.value)
    assert "'patterns/hiro.patt' is 2 bytes, manifest says" in msg
    assert "'device.json' is missing" in msg
    assert "'notes.txt' is not in the manifest" in msg


def test_scene_is_shipped_with_its_mesh_and_markers(tmp_path: Path) -> None:
    src = tmp_path / "src"
    src.mkdir()
    (src / "tri.obj").write_text("v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n")
    (src / "kanji.patt").write_bytes(data_path("patt.kanji").read_bytes())
    (src / "scene.yaml").write_text(
        "markers:\n  kanji: {pattern: kanji.patt, size_mm: 60}\n"
        "objects:\n"
        "  - {name: tri, marker: kanji, mesh: tri.obj, material: {type: diffuse}}\n"
        "  - {name: ball, marker: hiro, mesh: {primitive: sphere, radius: 20},"
        " material: {type: reflection}}\n"
    )
    out = tmp_path / "bundle"
    report = build_bundle(out, "xoom", scene=src / "scene.yaml")
    assert report.markers == ("hiro", "kanji")
    from andar_py.scene import Scene

    scene = Scene.load(out / "scene.yaml")
    assert scene.markers["kanji"].pattern == out / "patterns" / "kanji.patt"
    assert scene.markers["kanji"].size_mm == 60.0
    assert (out / "meshes" / "tri.obj").read_bytes() == (src / "tri.obj").read_bytes()
    verify_bundle(out)


def test_andar_bundle_command_writes_and_reports_json(tmp_path: Path, capsys) -> None:
    out = tmp_path / "cli"
    kanji = f"kanji={data_path('patt.kanji')}:60"
    rc = andar_main(["bundle", "--device", "xoom", "--out", str(out), "--marker", kanji, "--json"])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    assert report["device"] == "xoom" and report["markers"] == ["kanji"]
    assert {f["path"] for f in report["files"]} == {f["path"] for f in verify_bundle(out)["files"]}


def test_andar_bundle_command_fails_with_one_line_and_status_2(tmp_path: Path, capsys) -> None:
    rc = andar_main(["bundle", "--device", "nokia", "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "nokia" in err
    assert not (tmp_path / "x").exists()
    rc = andar_main(
        ["bundle", "--device", "xoom", "--out", str(tmp_path / "y"), "--marker", "oops"]
    )
    assert rc == 2 and "NAME=PATT[:SIZE_MM]" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("text", "name", "path", "size"),
    [
        ("hiro=patt.hiro", "hiro", "patt.hiro", 80.0),
        ("k=dir/patt.kanji:60", "k", "dir/patt.kanji", 60.0),
        ("c=C:/m/x.patt", "c", "C:/m/x.patt", 80.0),
    ],
)
def test_marker_arguments_parse_like_andar_track(text, name, path, size) -> None:
    m = parse_marker_arg(text)
    assert (m.name, m.pattern, m.size_mm) == (name, Path(path), size)


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("hiro", r"--marker must be NAME=PATT\[:SIZE_MM\], got 'hiro'"),
        ("hiro=p:-3", r"size must be > 0 mm, got '-3'"),
        ("../x=p", r"marker name '\.\./x' must be letters"),
    ],
)
def test_bad_marker_arguments_raise_config_error(text: str, pattern: str) -> None:
    with pytest.raises(ConfigError, match=pattern):
        parse_marker_arg(text)


@pytest.mark.parametrize(
    ("markers", "pattern"),
    [
        ({"hiro": ("patt.hiro", "big")}, r"marker 'hiro': size_mm must be a number, got 'big'"),
        ({"hiro": ("p", 80, 1)}, r"marker 'hiro': expected pattern or \(pattern, size_mm\)"),
        ({"hiro": 5}, r"marker 'hiro': pattern must be a pattern file path, got 'int'"),
    ],
)
def test_bad_marker_mappings_raise_config_error(
    tmp_path: Path, markers: dict, pattern: str
) -> None:
    with pytest.raises(ConfigError, match=pattern):
        build_bundle(tmp_path / "b", "xoom", markers=markers)
    assert not (tmp_path / "b").exists()


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"markers": 5}, r"markers must be a mapping .* got int 5"),
        ({"markers": "hiro=patt.hiro"}, r"markers must be a mapping .* got str 'hiro=patt\.hiro'"),
        ({"programs": 5}, r"programs file must be a path .*got int 5"),
    ],
    ids=["markers-int", "markers-str", "programs-int"],
)
def test_bad_bundle_arguments_raise_config_error_before_any_work(
    tmp_path: Path, kwargs: dict, pattern: str
) -> None:
    with pytest.raises(ConfigError, match=pattern):
        build_bundle(tmp_path / "b", "xoom", **kwargs)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("size", "pattern"),
    [
        (-5.0, r"marker 'hiro': size_mm must be > 0 mm, got -5\.0"),
        (1e9, r"marker 'hiro': size_mm 1000000000\.0 is outside .*MAX_MARKER_SIZE_MM"),
    ],
)
def test_a_marker_entry_refuses_a_size_the_tracker_would_refuse(size, pattern) -> None:
    with pytest.raises(ConfigError, match=pattern):
        MarkerEntry("hiro", data_path("patt.hiro"), size)


def test_a_scene_given_as_bytes_is_bundled(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.yaml").write_text(
        "objects:\n  - {name: b, mesh: {primitive: cube}, material: {type: diffuse}}\n"
    )
    build_bundle(tmp_path / "b", "xoom", scene=b"scene.yaml")
    assert "scene.yaml" in {f["path"] for f in verify_bundle(tmp_path / "b")["files"]}


@pytest.mark.parametrize(
    ("manifest", "pattern"),
    [
        (b"\xff\xfe", r"manifest\.json': not UTF-8 text"),
        (b'{"format": "andar-bundle", "files": 5}', r"'files' must be a list, got 5"),
        (b'{"format": "andar-bundle", "files": [{"path": 5}]}', r"files\[0\] must be"),
    ],
)
def test_verify_names_a_malformed_manifest(tmp_path: Path, manifest: bytes, pattern: str) -> None:
    (tmp_path / "manifest.json").write_bytes(manifest)
    with pytest.raises(FormatError, match=pattern):
        verify_bundle(tmp_path)


def test_a_scene_marker_name_that_is_no_file_name_is_refused_and_nothing_is_written(
    tmp_path: Path,
) -> None:
    # the name becomes patterns/NAME.patt: once patterns/ exists (made for '-a', which sorts
    # first), patterns/../../evil.patt lands beside the output folder
    work = tmp_path / "work"
    work.mkdir()
    (work / "scene.yaml").write_text(
        'markers:\n  "-a": {pattern: patt.kanji}\n  "../../evil": {pattern: patt.kanji}\n'
        "objects:\n"
        '  - {name: b, marker: "../../evil", mesh: {primitive: cube}, material: {type: diffuse}}\n'
        '  - {name: c, marker: "-a", mesh: {primitive: cube}, material: {type: diffuse}}\n'
    )
    with pytest.raises(ConfigError, match=r"scene .*scene\.yaml.*marker name '\.\./\.\./evil'"):
        build_bundle(work / "out", "xoom", scene=work / "scene.yaml")
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["scene.yaml", "work"]


def test_an_unreadable_pattern_fails_before_the_shaders_are_validated(
    tmp_path: Path, monkeypatch
) -> None:
    import android_bridge.bundle as bundle

    def must_not_run(*args, **kwargs):
        raise AssertionError("the shaders were validated before the pattern was read")

    monkeypatch.setattr(bundle, "analyze_program", must_not_run)
    (tmp_path / "bad.patt").write_text("not a pattern\n")
    with pytest.raises(FormatError, match=r"bad\.patt"):
        build_bundle(tmp_path / "b", "xoom", markers=[f"k={tmp_path / 'bad.patt'}"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.patt"]


def test_a_mesh_that_cannot_be_read_when_copied_is_a_scene_error_naming_the_object(
    tmp_path: Path, monkeypatch
) -> None:
    import android_bridge.bundle as bundle

    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n")
    (tmp_path / "s.yaml").write_text(
        "objects:\n  - {name: t, mesh: tri.obj, material: {type: diffuse}}\n"
    )
    validate = bundle._shader_files

    def then_the_mesh_goes(*args, **kwargs):  # removed after the scene was checked
        result = validate(*args, **kwargs)
        (tmp_path / "tri.obj").unlink()
        return result

    monkeypatch.setattr(bundle, "_shader_files", then_the_mesh_goes)
    with pytest.raises(SceneError, match=r"s\.yaml': objects\[0\]\.mesh: cannot read OBJ file"):
        build_bundle(tmp_path / "out", "xoom", scene=tmp_path / "s.yaml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]
