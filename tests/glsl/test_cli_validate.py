"""``andar validate``: exit codes, the exact --json shape, the human format."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from andar_py.cli import main

RESULT_KEYS = {
    "file",
    "stage",
    "device",
    "defines",
    "ok",
    "diagnostics",
    "uniform_vectors",
    "varying_vectors",
    "attributes",
    "samplers",
    "cycles_per_fragment",
}


def _json(capsys) -> dict:
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1, out
    return json.loads(out[0])


def test_shipped_programs_pass_on_every_device_with_exact_json_keys(capsys):
    assert main(["validate", "--json"]) == 0
    results = _json(capsys)["results"]
    assert {r["device"] for r in results} == {"droid", "harmony", "xoom", "es2-minimum", "desktop"}
    for r in results:
        assert set(r) == RESULT_KEYS
        assert r["stage"] in ("vertex", "fragment")
        assert r["ok"] is True
        for d in r["diagnostics"]:
            assert set(d) == {"line", "severity", "rule", "message"}
        applicable = not any(d["rule"] == "not_applicable" for d in r["diagnostics"])
        if r["stage"] == "fragment" and applicable:
            assert r["cycles_per_fragment"] > 0


def test_variant_needing_a_missing_extension_is_not_applicable_not_failed(capsys):
    assert main(["validate", "--device", "harmony", "--json"]) == 0
    results = _json(capsys)["results"]
    na = [r for r in results if any(d["rule"] == "not_applicable" for d in r["diagnostics"])]
    assert na, "refraction's DEPTH_TEXTURE variants need GL_OES_depth_texture"
    assert all(r["ok"] and "DEPTH_TEXTURE" in r["defines"] for r in na)
    assert all("GL_OES_depth_texture" in r["diagnostics"][0]["message"] for r in na)


def test_bad_shader_exits_1_and_prints_file_line_severity_rule(corpus: Path, capsys):
    path = corpus / "bad_while_loop.frag"
    assert main(["validate", str(path), "--device", "droid"]) == 1
    out = capsys.readouterr().out
    assert "FAIL droid" in out
    assert "bad_while_loop.frag:9: error appendix_a_loop: " in out


def test_define_flag_reaches_the_shader(corpus: Path, capsys):
    path = corpus / "defines_variant.frag"
    assert main(["validate", str(path), "--device", "droid", "--json"]) == 1
    capsys.readouterr()
    assert main(["validate", str(path), "--device", "droid", "--define", "TINT=0.5", "--json"]) == 0
    (result,) = _json(capsys)["results"]
    assert result["defines"] == {"TINT": "0.5"}


def test_folder_path_validates_each_shader(corpus: Path, capsys):
    assert main(["validate", str(corpus / "include"), "--json"]) == 2  # holds no .vert/.frag
    assert "no .vert or .frag" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["validate", "no_such_file.frag"], "does not exist"),
        (["validate", "--device", "no_such_device"], "no_such_device"),
        (["validate", "--define", "=1"], "NAME=VALUE"),
    ],
)
def test_usage_and_io_errors_exit_2(argv, match, capsys):
    assert main(argv) == 2
    assert match in capsys.readouterr().err


def test_json_error_object_on_failure(capsys):
    assert main(["validate", "no_such_file.frag", "--json"]) == 2
    err = _json(capsys)["error"]
    assert err["type"] == "ShaderError" and "no_such_file.frag" in err["message"]


def test_vert_and_frag_of_the_same_name_are_linked(corpus: Path, tmp_path: Path, capsys):
    import shutil

    shutil.copy(corpus / "good_minimal.vert", tmp_path / "shader.vert")
    shutil.copy(corpus / "bad_varying_undeclared.frag", tmp_path / "shader.frag")
    argv = ["validate", str(tmp_path / "shader.vert"), str(tmp_path / "shader.frag")]
    assert main([*argv, "--device", "droid", "--json"]) == 1
    results = _json(capsys)["results"]
    assert [r["stage"] for r in results] == ["vertex", "fragment"]
    (diag,) = results[1]["diagnostics"]
    assert (diag["rule"], diag["line"]) == ("varying_undeclared", 12)
    # alone, the fragment shader cannot know what the vertex shader declares
    assert main(["validate", str(tmp_path / "shader.frag"), "--device", "droid"]) == 0
