"""The GLSL ES 1.00 rules the validator checks itself, on shaders as apps write them: what the
specification allows passes (no #version, prefix loop steps, non-reserved words, sequences in
constants, unknown extensions enabled), and what it forbids fails, with the phase and the
section in the message."""

from __future__ import annotations

import pytest

from andar_py.glsl.source import ShaderSource
from andar_py.glsl.validate import validate_sources
from andar_py.profiles import load_profile

PROFILE = load_profile("es2-minimum")
VS = "attribute vec4 p;\nvarying float v;\nvoid main() { v = p.x; gl_Position = p; }\n"
FS = "precision mediump float;\nvarying float v;\nvoid main() { gl_FragColor = vec4(v); }\n"


def _check(vs: str | None, fs: str | None):
    vertex = ShaderSource.from_text(vs, "vertex", "app.vert") if vs is not None else None
    fragment = ShaderSource.from_text(fs, "fragment", "app.frag") if fs is not None else None
    return validate_sources(vertex, fragment, PROFILE)


def _rules(report, severity: str = "error") -> set[str]:
    return {d.rule for d in report.diagnostics if d.severity == severity}


@pytest.mark.parametrize(
    "fs",
    [
        FS,  # no #version at all: GLSL ES 1.00 (section 3.4)
        "// a comment\n\n/* and another */\n#version 100\n" + FS,
        "precision mediump float;\nvarying float v;\nvoid main() { float s = 0.0;\n"
        "for (int i = 0; i < 3; ++i) s += v;\nfor (int j = 3; j > 0; --j) s += v;\n"
        "gl_FragColor = vec4(s); }\n",
        "precision mediump float;\nvarying float v;\nvoid main() { float case = v; float "
        "active = v;"
        " float common = v; float filter = v; float partition = v; float samplerCubeArray = v;\n"
        "gl_FragColor = vec4(case + active + common + filter + partition + samplerCubeArray); }\n",
        "precision mediump float;\nconst float k = (1.0, 0.5);\nvarying float v;\n"
        "void main() { gl_FragColor = vec4(k * v); }\n",
        "#extension GL_some_unknown_ext : enable\n" + FS,
        "#pragma STDGL invariant(all)\n" + FS,
        # a body declaration hides a parameter: the body is a nested scope (section 4.2.2)
        "precision mediump float;\nvarying float v;\nfloat f(float x) { float x = 2.0; return "
        "x; }\n"
        "void main() { gl_FragColor = vec4(f(v)); }\n",
    ],
    ids=[
        "no_version",
        "version_after_comments",
        "prefix_loop_steps",
        "words_es100_does_not_reserve",
        "sequence_in_constant",
        "unknown_extension_enabled",
        "invariant_all_in_fragment",
        "parameter_hidden_in_body",
    ],
)
def test_shaders_the_specification_allows_pass(fs):
    report = _check(VS, fs)
    assert report.ok, [d.format() for d in report.errors]


def test_a_missing_version_is_reported_as_info_never_as_an_error():
    report = _check(VS, FS)
    notes = [d for d in report.diagnostics if d.rule == "version"]
    assert {d.severity for d in notes} == {"info"}
    assert "GLSL ES 1.00" in notes[0].message and "3.4" in notes[0].message


def test_prefix_loop_steps_are_noted_at_info():
    report = _check(
        VS, "precision mediump float;\nvoid main() { for (int i = 0; i < 2; ++i) {} }\n"
    )
    (note,) = [d for d in report.diagnostics if d.rule == "appendix_a_loop"]
    assert note.severity == "info" and "Appendix A" in note.message


@pytest.mark.parametrize(
    "vs, fs, rule, phase",
    [
        (VS.replace("varying float v", "invariant varying float v"), FS, "invariance", "link"),
        (VS, FS.replace("varying float v", "invariant varying float v"), "invariance", "link"),
        ("#pragma STDGL invariant(all)\n" + VS, FS, "invariance", "link"),
        (
            VS,
            "precision mediump float;\ninvariant gl_FragCoord;\nvoid main() { gl_FragColor = "
            "gl_FragCoord; }\n",
            "invariance",
            "link",
        ),
        (
            "attribute vec4 p;\nvoid main() { gl_PointSize = 1.0; gl_Position = p; }\n",
            "precision mediump float;\ninvariant gl_PointCoord;\n"
            "void main() { gl_FragColor = vec4(gl_PointCoord, 0.0, 1.0); }\n",
            "invariance",
            "link",
        ),
        (
            VS,
            "precision mediump float;\ninvariant gl_FrontFacing;\nvoid main() { gl_FragColor = "
            "vec4(1.0); }\n",
            "invariance",
            "compile",
        ),
        (
            "attribute vec4 p;\nstruct S { float a; };\nuniform S s;\nvoid main() { "
            "gl_Position = p * s.a; }\n",
            "precision mediump float;\nstruct S { float a; float b; };\nuniform S s;\n"
            "void main() { gl_FragColor = vec4(s.a); }\n",
            "uniform_mismatch",
            "link",
        ),
        (
            "attribute vec4 p;\nstruct S { float a; };\nuniform S s;\nvoid main() { "
            "gl_Position = p * s.a; }\n",
            "precision mediump float;\nstruct T { float a; };\nuniform T s;\n"
            "void main() { gl_FragColor = vec4(s.a); }\n",
            "uniform_mismatch",
            "link",
        ),
        (
            "attribute vec4 p;\nuniform highp float u;\nvoid main() { gl_Position = p * u; }\n",
            "precision mediump float;\nuniform mediump float u;\nvoid main() { gl_FragColor = "
            "vec4(u); }\n",
            "uniform_mismatch",
            "link",
        ),
        (
            VS,
            "precision mediump float;\nvarying float v;\nfloat f(struct S { float a; } s) { "
            "return s.a; }\n"
            "void main() { gl_FragColor = vec4(v); }\n",
            "struct_in_signature",
            "compile",
        ),
        (
            VS,
            "precision mediump float;\nvarying float v;\nstruct S { float a; };\n"
            "void main() { S s = S(v); S t = +s; gl_FragColor = vec4(t.a); }\n",
            "unary_operand",
            "compile",
        ),
        (
            VS,
            "precision mediump float;\nvarying float v;\nstruct S { float a; };\n"
            "void main() { S s = S(v); ++s; gl_FragColor = vec4(s.a); }\n",
            "unary_operand",
            "compile",
        ),
        (
            VS,
            "precision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); gl_FragData[0] "
            "= vec4(0.0); }\n",
            "fragment_outputs",
            "compile",
        ),
        (
            VS,
            "precision mediump float;\nfloat f(float x);\nfloat g(float x) { return f(x); }\n"
            "float f(float x) { return g(x); }\nvoid main() { gl_FragColor = vec4(f(1.0)); }\n",
            "recursion",
            "compile",
        ),
        (
            VS,
            "precision mediump float;\nvec4 shade() { return vec4(1.0); }\n",
            "entry_point",
            "link",
        ),
        (VS, "#extension GL_some_unknown_ext : require\n" + FS, "extension_unknown", "compile"),
    ],
    ids=[
        "varying_invariant_in_vertex_only",
        "varying_invariant_in_fragment_only",
        "invariant_all_in_vertex_only",
        "fragcoord_without_position",
        "pointcoord_without_pointsize",
        "frontfacing_invariant",
        "uniform_struct_members",
        "uniform_struct_names",
        "uniform_precision_both_used",
        "struct_in_parameter_list",
        "unary_plus_on_struct",
        "increment_of_struct",
        "fragcolor_and_fragdata",
        "static_recursion",
        "no_main",
        "unknown_extension_required",
    ],
)
def test_shaders_the_specification_forbids_fail_with_their_rule_and_phase(vs, fs, rule, phase):
    report = _check(vs, fs)
    assert not report.ok
    found = [d for d in report.errors if d.rule == rule]
    assert found, [d.format() for d in report.errors]
    assert found[0].phase == phase
    assert "§" in found[0].message or "section" in found[0].message


def test_a_uniform_precision_mismatch_with_one_user_is_a_warning_as_mesa_links_it():
    report = _check(
        "attribute vec4 p;\nuniform highp float u;\nvoid main() { gl_Position = p * u; }\n",
        "precision mediump float;\nuniform mediump float u;\nvoid main() { gl_FragColor = "
        "vec4(1.0); }\n",
    )
    assert report.ok
    assert "uniform_mismatch" in _rules(report, "warning")


def test_the_fragment_outputs_rule_counts_assignments_in_functions_never_called():
    report = _check(
        VS,
        "precision mediump float;\nvoid unused() { gl_FragData[0] = vec4(0.0); }\n"
        "void main() { gl_FragColor = vec4(1.0); }\n",
    )
    assert "fragment_outputs" in _rules(report)


def test_a_recursion_message_names_the_cycle():
    report = _check(
        VS,
        "precision mediump float;\nfloat f(float x) { return f(x); }\n"
        "void main() { gl_FragColor = vec4(f(1.0)); }\n",
    )
    (error,) = [d for d in report.errors if d.rule == "recursion"]
    assert "f -> f" in error.message and error.line == 2


def test_non_ascii_and_nul_give_diagnostics_on_their_lines_not_exceptions():
    report = _check(VS, "precision mediump float;\nvarying float v\u00e9;\nvoid main() {}\n")
    assert [(d.line, d.rule) for d in report.errors][:1] == [(2, "character_set")]
    report = _check(VS, "precision mediump float;\n\0\nvoid main() {}\n")
    assert [(d.line, d.rule) for d in report.errors][:1] == [(2, "character_set")]
    report = _check(VS, "// \u00e9t\u00e9\n" + FS)
    assert report.ok and "character_set" in _rules(report, "info")
