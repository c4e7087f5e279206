"""dEQP's GLES2 shader cases (vendored in tests/glsl/deqp/): the format, the programs dEQP
builds from them, and how often the validator and the real driver agree with their verdicts."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from andar_py.errors import FormatError
from andar_py.glsl.deqp import (
    SKIP_DRAW_BUFFERS,
    SKIP_FULL_SUPPORT,
    SKIP_ONLY_ES100,
    agreement,
    judge,
    parse_file,
    parse_text,
)
from andar_py.glsl.source import ShaderSource
from andar_py.glsl.validate import validate_programs
from andar_py.profiles import load_profile

from .conftest import require_gles_driver

DEQP = Path(__file__).resolve().parent / "deqp"
FILES = sorted(DEQP.glob("*.test"))
# dEQP's GLES2 cases assume fragment highp (they declare it unguarded): the ES 2.0 minimum
# limits, with the optional fragment highp (GLSL ES 1.00 section 4.5.4) present.
PROFILE = dataclasses.replace(
    load_profile("es2-minimum"), name="es2-minimum+highp", fragment_highp=True
)


@pytest.fixture(scope="module")
def cases():
    return [case for path in FILES for case in parse_file(path)]


@pytest.fixture(scope="module")
def programs(cases):
    return [case.program() for case in cases]


@pytest.fixture(scope="module")
def reports(cases, programs):
    jobs = [
        (
            ShaderSource.from_text(vs, "vertex", f"{case.full_name}.vert"),
            ShaderSource.from_text(fs, "fragment", f"{case.full_name}.frag"),
            PROFILE,
        )
        for case, (vs, fs) in zip(cases, programs)
    ]
    return validate_programs(jobs)


def test_the_vendored_suite_is_dEQPs_19_files_of_1443_case_blocks(cases):
    assert len(FILES) == 19
    assert "Apache License" in (DEQP / "LICENSE").read_text()
    blocks = sum(
        1
        for path in FILES
        for line in path.read_text().splitlines()
        if line.split()[:1] == ["case"]
    )
    assert blocks == 1443
    # a `both` block is two cases (vertex and fragment), as dEQP runs it
    assert len(cases) == 2793
    assert {c.kind for c in cases} == {"vertex_only", "fragment_only", "complete"}
    assert len({c.full_name for c in cases}) == len(cases)


def test_every_case_expands_to_a_program_without_template_parameters(programs):
    for vs, fs in programs:
        assert "${" not in vs and "${" not in fs


def test_validator_agrees_with_deqp_on_at_least_99_percent_of_judged_cases(
    cases, reports, record_property
):
    result = agreement(judge(c, r.outcome) for c, r in zip(cases, reports))
    print(f"\nvalidator vs dEQP GLES2 on {PROFILE.name}: {result.summary()}")
    record_property("deqp_agreement", result.summary())
    assert set(result.skipped) <= {SKIP_FULL_SUPPORT}, result.skipped
    assert result.judged + sum(result.skipped.values()) == len(cases)
    wrong = [
        f"{j.case.full_name}: expected {j.case.expected}, got {j.outcome}"
        for j in result.disagreements
    ]
    assert result.rate >= 0.99, wrong[:20]


def test_validator_fails_deqp_cases_for_the_right_phase(cases, reports):
    # a compile_fail case must not pass by failing only at link time (dEQP counts that
    # as a quality warning, not a pass)
    by_expect = {"compile_fail": 0, "link_fail": 0}
    for case, report in zip(cases, reports):
        if case.expected in by_expect and report.outcome == case.expected:
            by_expect[case.expected] += 1
    assert by_expect["compile_fail"] >= 990
    assert by_expect["link_fail"] == 10


def test_real_driver_agrees_with_deqp_on_at_least_99_percent(cases, programs, record_property):
    driver = require_gles_driver()
    verdicts = driver.check_many(programs)
    result = agreement(
        judge(c, v.outcome, es3_context=True, draw_buffers=4) for c, v in zip(cases, verdicts)
    )
    print(f"\n{driver.info.describe()} vs dEQP GLES2: {result.summary()}")
    record_property("driver_deqp_agreement", result.summary())
    assert set(result.skipped) <= {SKIP_ONLY_ES100, SKIP_DRAW_BUFFERS}
    assert result.rate >= 0.99, [j.case.full_name for j in result.disagreements]


# --------------------------------------------------------------------------- the format

BOTH = """
group demo "A group"
    case negate
        values
        {
            input float in0 = [ 1.0 | -2.5 ];
            output float out0 = [ -1.0 | 2.5 ];
        }
        both ""
            precision mediump float;
            ${DECLARATIONS}
            void main()
            {
                out0 = -in0;
                ${OUTPUT}
            }
        ""
    end
end
"""


def test_a_both_case_is_run_as_a_vertex_and_a_fragment_case_as_deqp_does():
    vertex_case, fragment_case = parse_text(BOTH, "demo.test")
    assert vertex_case.full_name == "dEQP-GLES2.functional.shaders.demo.demo.negate_vertex"
    assert fragment_case.name == "negate_fragment"
    vs, fs = vertex_case.program()
    # the tested stage gets the value declarations; the generated one compares the outputs
    assert "attribute highp vec4 dEQP_Position;\nattribute float in0;\nvarying float out0;" in vs
    assert "gl_Position = dEQP_Position;" in vs
    assert fs.startswith("#version 100\nprecision mediump float;")
    assert "bool isOk (float a, float b, float eps)" in fs
    assert "uniform float ref_out0;" in fs and "gl_FragColor = vec4(RES, RES, RES, 1.0);" in fs
    vs, fs = fragment_case.program()
    assert vs.startswith("#version 100\nprecision highp float;")
    assert "attribute float a_in0;\nvarying float in0;" in vs
    assert "uniform float ref_out0;\nfloat out0;" in fs


def test_indentation_of_the_first_line_is_taken_off_every_line():
    (case, _) = parse_text(BOTH, "demo.test")
    assert case.vertex_template is not None
    assert case.vertex_template.startswith("precision mediump float;\n${DECLARATIONS}\n")


def test_single_line_templates_keep_the_line_numbers():
    text = BOTH.replace("${DECLARATIONS}", "${DECLARATIONS:single-line}")
    vs, _ = parse_text(text, "demo.test")[0].program()
    assert vs.splitlines()[1].startswith("attribute highp vec4 dEQP_Position; attribute float")


@pytest.mark.parametrize(
    "text, message",
    [
        ('case x\n  expect bogus\n  both ""\nvoid main(){}\n""\nend\n', r"t\.test:2: .*bogus"),
        ('case x\n  vertex ""\nvoid main(){}\n""\nend\n', r"t\.test:\d+: .*'both' source or"),
        ('group g "d"\ncase x\n both ""\nvoid main(){}\n""\nend\n', r"group 'g' has no 'end'"),
        ('case x\n  both ""\nvoid main(){}\n', r"t\.test:2: unterminated shader source"),
        ("case x\n  values { input vec9 a = 1.0; }\nend\n", r"unknown value type 'vec9'"),
        ("case x\n  version 300 es\nend\n", r"not GLSL ES 1\.00"),
    ],
)
def test_malformed_test_files_raise_format_error_naming_file_and_line(text, message):
    with pytest.raises(FormatError, match=message):
        parse_text(text, "t.test")


def test_text_that_is_not_a_str_is_a_format_error():
    with pytest.raises(FormatError, match=r"t\.test: a \.test file's text must be a str.*bytes"):
        parse_text(b"case x\nend\n", "t.test")


def test_an_undefined_template_parameter_is_a_format_error():
    (case, _) = parse_text(BOTH.replace("${OUTPUT}", "${NOT_A_PARAMETER}"), "t.test")
    with pytest.raises(FormatError, match=r"NOT_A_PARAMETER.*vertex stage"):
        case.program()
