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


# --------------------------------------------------------------------------- the real driver


def test_the_drivers_verdict_is_shown_beside_each_program(capsys):
    from .conftest import require_gles_driver

    require_gles_driver()
    assert main(["validate", "--device", "droid"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    applicable = [ln for ln in lines if "(program " in ln and not ln.startswith("n/a")]
    driver_lines = [ln for ln in lines if ln.startswith("    driver (")]
    assert len(driver_lines) == len(applicable) // 2  # one per program, beside its two stages
    assert "compiles and links" in out
    assert "verdict sources: glslang" in out and "driver (the language only" in out
    assert "0 disagreement(s)" in out.splitlines()[-1]


def test_json_reports_each_programs_driver_verdict_and_what_each_source_owns(capsys):
    from .conftest import require_gles_driver

    require_gles_driver()
    assert main(["validate", "--device", "xoom", "--json"]) == 0
    doc = _json(capsys)
    assert doc["driver"]["available"] is True and doc["driver"]["used"] is True
    assert "Appendix A" in doc["driver"]["owns"]
    assert doc["programs"], "one entry per applicable program"
    for program in doc["programs"]:
        assert program["outcome"] == "pass" and program["disagreements"] == []
        assert program["verdicts"] == {"glslang": "pass", "project": "pass", "driver": "pass"}
        assert program["driver"]["outcome"] == "pass"
        assert set(program["driver"]["stages"]) == {"vertex", "fragment"}


def test_no_driver_leaves_the_driver_out(capsys):
    assert main(["validate", "--device", "droid", "--no-driver", "--json"]) == 0
    doc = _json(capsys)
    assert doc["driver"]["used"] is False
    assert all(p["driver"] is None for p in doc["programs"])


def test_asking_for_a_driver_that_is_not_there_exits_2_with_the_install_hint(monkeypatch, capsys):
    from andar_py.glsl import driver

    def missing():
        raise driver.DriverUnavailable(f"cannot load libEGL (test); {driver.DRIVER_INSTALL_HINT}")

    monkeypatch.setattr(driver, "get_driver", missing)
    assert main(["validate", "--device", "droid", "--driver"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "libEGL" in err[0] and "apt-get install" in err[0]


def test_without_a_driver_the_default_run_says_so_and_still_validates(monkeypatch, capsys):
    from andar_py.glsl import driver

    monkeypatch.setattr(driver, "driver_status", lambda: (False, "no EGL display (test)"))
    assert main(["validate", "--device", "droid"]) == 0
    assert "driver: not used (no EGL display (test))" in capsys.readouterr().out


def test_a_disagreement_with_the_driver_is_flagged_but_does_not_fail(monkeypatch, corpus, capsys):
    from andar_py.glsl import driver

    class Rejecting:
        info = driver.DriverInfo("test", "test driver", "OpenGL ES 2.0 test", "1.00")

        def check_many(self, programs):
            return [
                driver.DriverVerdict(
                    "test driver",
                    driver.StageVerdict("vertex", True, "") if v is not None else None,
                    driver.StageVerdict("fragment", False, "0:1: error: rejected") if f else None,
                    None,
                )
                for v, f in programs
            ]

    monkeypatch.setattr(driver, "get_driver", Rejecting)
    monkeypatch.setattr(driver, "driver_status", lambda: (True, "test driver"))
    path = corpus / "good_minimal.frag"
    assert main(["validate", str(path), "--device", "droid"]) == 0
    out = capsys.readouterr().out
    assert "driver (test driver): does not compile" in out
    assert "verdicts: glslang pass, project pass, driver compile_fail" in out
    assert (
        "DISAGREEMENT fragment: the validator says it compiles, the driver says it does not" in out
    )
    assert "1 disagreement(s)" in out


def test_an_app_shader_without_version_validates_from_the_command_line(tmp_path: Path, capsys):
    (tmp_path / "app.vert").write_text("attribute vec4 p;\nvoid main() { gl_Position = p; }\n")
    (tmp_path / "app.frag").write_text(
        "precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); }\n"
    )
    argv = [
        "validate",
        str(tmp_path / "app.vert"),
        str(tmp_path / "app.frag"),
        "--device",
        "es2-minimum",
    ]
    assert main([*argv, "--json"]) == 0
    for result in _json(capsys)["results"]:
        assert result["ok"] and {d["severity"] for d in result["diagnostics"]} <= {"info"}
