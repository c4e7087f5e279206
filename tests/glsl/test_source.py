"""The shader loader: #define injection with #line, #include resolution, caching, manifest."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from andar_py.errors import FormatError, ShaderError
from andar_py.glsl import validate_shader
from andar_py.glsl.source import (
    MANIFEST_PATH,
    clear_cache,
    load_manifest,
    load_source,
    normalize_defines,
)
from andar_py.render import programs


def test_render_programs_is_the_same_loader():
    assert programs.load_source is load_source
    assert programs.load_manifest is load_manifest


def test_defines_go_right_after_version_followed_by_a_line_directive(corpus: Path):
    src = load_source(corpus / "good_minimal.frag", {"B_FLAG": 1, "A_VALUE": "0.5"})
    lines = src.text.splitlines()
    assert lines[0] == "#version 100"
    assert lines[1:4] == ["#define A_VALUE 0.5", "#define B_FLAG 1", "#line 2 0"]
    assert src.defines == (("A_VALUE", "0.5"), ("B_FLAG", "1"))
    assert src.line_map[0] == (corpus / "good_minimal.frag", 1)
    assert src.line_map[1:4] == (None, None, None)
    assert src.line_map[4] == (corpus / "good_minimal.frag", 2)
    assert src.stage == "fragment"


def test_without_defines_the_text_is_the_file(corpus: Path):
    path = corpus / "good_minimal.vert"
    src = load_source(path)
    assert src.text == path.read_text()
    assert src.stage == "vertex"


def test_compile_error_line_maps_back_through_injected_defines(corpus: Path):
    path = corpus / "defines_variant.frag"
    for defines in (None, {"OTHER": 1}, {"OTHER": 1, "MORE": 2, "EVEN_MORE": "x"}):
        report = validate_shader(path, "droid", defines)
        lines = {(Path(d.file).name, d.line) for d in report.diagnostics if d.rule == "glslang"}
        assert ("defines_variant.frag", 11) in lines, (defines, lines)
    assert validate_shader(path, "droid", {"TINT": 0.25}).ok


def test_include_is_expanded_with_its_own_source_string(corpus: Path):
    src = load_source(corpus / "good_include.frag")
    helper = corpus / "include" / "helpers.glsl"
    assert src.files == (corpus / "good_include.frag", helper)
    assert "#include" not in src.text
    assert "#line 1 1" in src.text and "#line 5 0" in src.text
    assert src.origin(1, 4) == (helper, 4)
    assert (helper, 2) in src.line_map


def test_include_cycle_raises_naming_the_chain(corpus: Path):
    with pytest.raises(
        ShaderError,
        match=r"#include cycle: loader_cycle\.frag -> cycle_a\.glsl -> cycle_b\.glsl -> cycle_a",
    ):
        load_source(corpus / "loader_cycle.frag")


def test_include_depth_is_limited(corpus: Path):
    with pytest.raises(ShaderError, match=r"nested deeper than 8 levels: loader_deep\.frag"):
        load_source(corpus / "loader_deep.frag")


def test_missing_include_names_the_file_line_and_folders(corpus: Path):
    with pytest.raises(
        ShaderError, match=r"loader_missing_include\.frag:3: #include 'no_such_file"
    ):
        load_source(corpus / "loader_missing_include.frag")


@pytest.mark.parametrize(
    ("defines", "match"),
    [
        ({"GL_MINE": 1}, "reserved"),
        ({"A__B": 1}, "reserved"),
        ({"1ABC": 1}, "not a GLSL identifier"),
        ({"A": "1\n#define B 2"}, "line break"),
        ({"A": [1]}, "must be an int, float or string"),
    ],
)
def test_bad_defines_are_rejected(corpus: Path, defines, match):
    with pytest.raises(ShaderError, match=match):
        load_source(corpus / "good_minimal.frag", defines)


def test_boolean_and_empty_defines_normalise():
    assert normalize_defines({"ON": True, "OFF": False, "EMPTY": None}) == (
        ("EMPTY", ""),
        ("OFF", "0"),
        ("ON", "1"),
    )


def test_unknown_suffix_and_missing_file_raise(corpus: Path):
    with pytest.raises(ShaderError, match="not found"):
        load_source("no_such_shader.frag")
    with pytest.raises(ShaderError, match=r"suffix '\.md'"):
        load_source(corpus / "README.md")


def test_sources_are_cached_by_file_defines_and_profile(corpus: Path, tmp_path: Path):
    clear_cache()
    shutil.copy(corpus / "good_include.frag", tmp_path / "shader.frag")
    (tmp_path / "include").mkdir()
    shutil.copy(corpus / "include" / "helpers.glsl", tmp_path / "include" / "helpers.glsl")
    path = tmp_path / "shader.frag"
    first = load_source(path)
    assert load_source(path) is first
    assert load_source(path, {"X": 1}) is not first
    assert load_source(path, profile="droid") is not first
    assert load_source(path, profile="droid") is load_source(path, profile="droid")
    stat = path.stat()
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000))
    assert load_source(path) is not first
    second = load_source(path)
    helper = tmp_path / "include" / "helpers.glsl"
    hstat = helper.stat()
    os.utime(helper, ns=(hstat.st_atime_ns, hstat.st_mtime_ns + 1_000_000))
    assert load_source(path) is not second


def test_shipped_manifest_parses_with_every_key():
    assert MANIFEST_PATH.is_file(), f"{MANIFEST_PATH} is missing"
    manifest = load_manifest()
    assert manifest["programs"]
    for entry in manifest["programs"].values():
        assert entry["vertex"].endswith(".vert") and entry["fragment"].endswith(".frag")
        for variant in entry["variants"]:
            assert set(variant) == {"defines", "requires"}


@pytest.mark.parametrize(
    ("body", "match"),
    [
        ("programs: {}\n", "non-empty mapping"),
        ("other: 1\n", "key 'programs'"),
        ("programs:\n  p:\n    vertex: a.vert\n", r"programs\.p\.vertex: file 'a\.vert'"),
        ("programs:\n  p:\n    vertex: x.frag\n", r"programs\.p\.vertex must be a \.vert"),
        (
            "programs:\n  p:\n    vertex: a.vert\n    bogus: 1\n",
            r"programs\.p: unknown key 'bogus'",
        ),
        ("programs:\n  p: {1: x, bogus: y}\n", r"programs\.p: unknown key 1"),
        ("programs: [\n", "invalid YAML"),
    ],
)
def test_bad_manifest_names_the_key(tmp_path: Path, body: str, match: str):
    manifest = tmp_path / "programs.yaml"
    manifest.write_text(body)
    with pytest.raises(FormatError, match=match):
        load_manifest(manifest)


def test_bad_variant_defines_in_manifest_name_the_key(tmp_path: Path, corpus: Path):
    shutil.copy(corpus / "good_minimal.vert", tmp_path / "a.vert")
    shutil.copy(corpus / "good_minimal.frag", tmp_path / "a.frag")
    manifest = tmp_path / "programs.yaml"
    manifest.write_text(
        "programs:\n  p:\n    vertex: a.vert\n    fragment: a.frag\n"
        "    variants:\n      - defines: {GL_BAD: 1}\n"
    )
    with pytest.raises(FormatError, match=r"programs\.p\.variants\[0\]\.defines"):
        load_manifest(manifest)
    manifest.write_text(
        "programs:\n  p:\n    vertex: a.vert\n    fragment: a.frag\n"
        "    variants:\n      - requires: depth\n"
    )
    with pytest.raises(FormatError, match=r"programs\.p\.variants\[0\]\.requires"):
        load_manifest(manifest)


def test_undecodable_manifest_is_a_format_error(tmp_path: Path):
    manifest = tmp_path / "programs.yaml"
    manifest.write_bytes(b"programs:\n  p: \xff\xfe\n")
    with pytest.raises(FormatError, match=r"programs\.yaml': not UTF-8 text"):
        load_manifest(manifest)
