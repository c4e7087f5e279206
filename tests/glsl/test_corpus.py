"""Every rule has a bad corpus shader that must trigger it on the marked line."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from andar_py.device import profile_names
from andar_py.glsl import analyze_program, load_source, validate_shader
from andar_py.profiles.rules import Rule, Scope

from .conftest import corpus_case, corpus_devices, corpus_good_for, corpus_names

BAD = corpus_names("bad_")
GOOD = corpus_names("good_")


def _check(case):
    if case.pair is None:
        return validate_shader(case.path, case.device)
    a, b = load_source(case.path), load_source(case.pair)
    vertex, fragment = (a, b) if a.stage == "vertex" else (b, a)
    return analyze_program(vertex, fragment, case.device)


def test_corpus_has_one_bad_shader_per_rule():
    fired = {rule for name in BAD for _, _, rule in corpus_case(name).expected}
    unreachable_here = {Rule.EXTENSION_UNKNOWN.value, Rule.ENTRY_POINT.value, Rule.LINK.value}
    # a portability warning never fails a shader: test_a_parameter_hidden_by_the_body_warns
    warning_only = {Rule.PARAMETER_HIDDEN.value}
    validator_rules = {r.value for r in Rule if r.scope is not Scope.GL}
    missing = validator_rules - fired - unreachable_here - warning_only
    assert not missing, f"no corpus shader exercises {sorted(missing)}"


def test_corpus_has_a_good_shader_for_every_validator_rule():
    covered = {rule for name in GOOD for rule in corpus_good_for(name)}
    unreachable_here = {Rule.LINK.value}  # glslang's link messages: the validator does not link
    validator_rules = {r.value for r in Rule if r.scope is not Scope.GL}
    missing = validator_rules - covered - unreachable_here
    assert not missing, f"no good corpus shader is written for {sorted(missing)}"
    assert covered <= validator_rules, (
        f"unknown rules in good-for markers: {covered - validator_rules}"
    )


@pytest.mark.parametrize("name", BAD)
def test_bad_shader_reports_its_rule_on_the_marked_line(name):
    case = corpus_case(name)
    assert case.expected, f"{name} has no '// expect: RULE' marker"
    report = _check(case)
    assert not report.ok
    found = {(d.file, d.line, d.rule) for d in report.diagnostics}
    for expected in case.expected:
        assert expected in found, f"{expected} not in {sorted(found)}"


@pytest.mark.parametrize("name", GOOD)
def test_good_shader_passes_on_every_profile(name):
    for device in corpus_devices(name, profile_names()):
        report = _check(dataclasses.replace(corpus_case(name), device=device))
        assert report.ok, (device, [d.format() for d in report.diagnostics])
        assert all(d.severity != "error" for d in report.diagnostics)


def test_error_inside_include_points_at_the_include_file(corpus: Path):
    report = validate_shader(corpus / "bad_include_error.frag", "droid")
    (diag,) = [d for d in report.diagnostics if d.rule == "glslang"]
    assert Path(diag.file) == corpus / "include" / "broken_helper.glsl"
    assert diag.line == 4
    assert "undeclared_scale" in diag.message


def test_guarded_highp_passes_where_fragment_highp_is_missing(corpus: Path):
    for device in ("harmony", "xoom", "es2-minimum", "droid"):
        assert validate_shader(corpus / "good_highp_guarded.frag", device).ok


def test_unguarded_highp_is_fine_on_a_device_with_fragment_highp(corpus: Path):
    assert validate_shader(corpus / "bad_fragment_highp.frag", "droid").ok


def test_guarded_extension_is_skipped_where_missing_and_used_where_present(corpus: Path):
    path = corpus / "good_extension_guarded.frag"
    assert validate_shader(path, "harmony").ok
    assert validate_shader(path, "droid").ok


def test_vertex_texture_fetch_is_fine_where_vertex_units_exist(corpus: Path):
    assert validate_shader(corpus / "bad_vertex_texture.vert", "droid").ok


def test_packing_that_a_naive_vector_count_rejects_passes(corpus: Path):
    vs = load_source(corpus / "good_varyings_8vec3_8float.vert")
    fs = load_source(corpus / "good_varyings_8vec3_8float.frag")
    report = analyze_program(vs, fs, "es2-minimum")
    assert report.ok, [d.format() for d in report.diagnostics]
    assert report.varying_vectors == 8


def test_builtin_fragcoord_counts_as_a_varying(corpus: Path):
    report = validate_shader(corpus / "bad_varying_packing_builtin.frag", "droid")
    (diag,) = [d for d in report.diagnostics if d.rule == "varying_packing"]
    assert "v_pair_a" in diag.message


@pytest.mark.parametrize("defines", [None, {"A": 1}, {"A": 1, "B": 2, "C": "x"}])
def test_lines_stay_put_with_injected_defines_and_includes(corpus: Path, defines):
    report = validate_shader(corpus / "bad_include_error.frag", "droid", defines)
    assert (str(corpus / "include" / "broken_helper.glsl"), 4, "glslang") in {
        (d.file, d.line, d.rule) for d in report.diagnostics
    }
    highp = validate_shader(corpus / "bad_fragment_highp_include.frag", "xoom", defines)
    assert (str(corpus / "include" / "highp_helper.glsl"), 4, "fragment_highp") in {
        (d.file, d.line, d.rule) for d in highp.diagnostics
    }
    direct = validate_shader(corpus / "bad_fragment_highp.frag", "harmony", defines)
    assert [(d.line, d.rule) for d in direct.diagnostics] == [(4, "fragment_highp")]


def test_a_parameter_hidden_by_the_body_warns_but_validates(corpus: Path):
    report = validate_shader(corpus / "good_parameter_hidden.frag", "droid")
    assert report.ok
    hidden = [(d.line, d.severity) for d in report.diagnostics if d.rule == "parameter_hidden"]
    assert hidden == [(12, "warning")]


@pytest.mark.parametrize(
    ("body", "warned"),
    [
        ("float x = 2.0; return x;", True),  # the body's outermost scope
        ("const mediump float y = 1.0, x = 2.0; return x + y;", True),  # a later declarator
        ("{ float x = 2.0; return x; }", False),  # an inner block may hide it anywhere
        ("if (x > 0.0) { float x = 1.0; return x; } return x;", False),
        ("for (int i = 0; i < 2; i++) { float x = 1.0; } return x;", False),
        ("x = 2.0; return x;", False),  # an assignment, not a declaration
        ("float y = float(x); return y;", False),
        ("vec2 v = vec2(x); return v.x;", False),
    ],
)
def test_only_outermost_body_declarations_count_as_hiding_a_parameter(tmp_path, body, warned):
    src = tmp_path / "f.frag"
    src.write_text(
        "precision mediump float;\n"
        f"float f(in float x) {{ {body} }}\n"
        "void main() { gl_FragColor = vec4(f(1.0)); }\n",
        encoding="utf-8",
    )
    report = validate_shader(src, "droid")
    assert report.ok, [d.format() for d in report.diagnostics]
    assert any(d.rule == "parameter_hidden" for d in report.diagnostics) is warned
