"""Nothing crashes the validator: every byte sequence, token soup or pathological shader gives
diagnostics, or a ShaderError that names the file (and, for a documented limit, the limit)."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from andar_py.errors import AndarError, ShaderError
from andar_py.glsl.ast import MAX_TYPE_NESTING
from andar_py.glsl.source import ShaderSource
from andar_py.glsl.validate import validate_shader, validate_sources
from andar_py.limits import MAX_EXPRESSION_DEPTH

from .conftest import require_gles_driver

_counter = itertools.count()


def _write(tmp_path: Path, data: bytes, suffix: str = ".frag") -> Path:
    path = tmp_path / f"fuzz{next(_counter)}{suffix}"
    path.write_bytes(data)
    return path


def _validate_or_named_error(path: Path):
    try:
        return validate_shader(path, "es2-minimum")
    except AndarError as exc:
        assert isinstance(exc, ShaderError), type(exc)
        assert path.name in str(exc), str(exc)
        assert "\n" not in str(exc).strip()
        return exc


@settings(deadline=None)
@given(st.binary(max_size=400))
def test_any_bytes_as_a_shader_file_give_diagnostics_or_a_shader_error_naming_it(
    tmp_path_factory, data
):
    path = _write(tmp_path_factory.mktemp("bytes"), data)
    out = _validate_or_named_error(path)
    if not isinstance(out, ShaderError):
        assert out.file == str(path) and isinstance(out.ok, bool)
        assert out.ok or out.errors


_GLSL_PIECES = st.sampled_from(
    [
        "precision",
        "mediump",
        "highp",
        "float",
        "int",
        "vec4",
        "mat3",
        "struct",
        "uniform",
        "varying",
        "attribute",
        "const",
        "invariant",
        "void",
        "main",
        "(",
        ")",
        "{",
        "}",
        "[",
        "]",
        ";",
        ",",
        "=",
        "+",
        "-",
        "*",
        "/",
        "++",
        "--",
        ".",
        "?",
        ":",
        "==",
        "&&",
        "return",
        "if",
        "else",
        "for",
        "while",
        "x",
        "y",
        "S",
        "1",
        "1.0",
        "0x10",
        "gl_FragColor",
        "gl_Position",
        "texture2D",
        "discard",
        "#define X",
        "#if 1",
        "#endif",
        "#version 100",
        "\n",
        "\u00e9",
        "\0",
        "$",
        "/*",
        "*/",
        "//",
        "case",
        "filter",
    ]
)


@settings(deadline=None)
@given(st.lists(_GLSL_PIECES, max_size=80), st.sampled_from(["vertex", "fragment"]))
def test_any_token_soup_validates_to_a_report(pieces, stage):
    src = ShaderSource.from_text(" ".join(pieces), stage, f"soup.{stage[:4]}")
    vertex, fragment = (src, None) if stage == "vertex" else (None, src)
    report = validate_sources(vertex, fragment, "es2-minimum")
    assert isinstance(report.ok, bool)
    assert all(d.severity in ("error", "warning", "info") for d in report.diagnostics)


def test_a_file_that_is_not_utf8_is_a_shader_error_naming_it(tmp_path: Path):
    path = _write(tmp_path, b"precision mediump float;\n\xff\xfe void main() {}\n")
    with pytest.raises(ShaderError, match=rf"{path.name}.*not UTF-8"):
        validate_shader(path, "droid")


@pytest.mark.parametrize(
    "data, line",
    [
        (b"\xef\xbb\xbfprecision mediump float;\nvoid main() {}\n", 1),  # a UTF-8 byte-order mark
        (b"precision mediump float;\nvoid main() { float a\x00 = 1.0; }\n", 2),
        (b"precision mediump float;\rvoid main() { float \xc3\xa9 = 1.0; }\r", 2),
    ],
)
def test_bom_nul_and_non_ascii_are_character_set_errors_on_their_line(tmp_path: Path, data, line):
    report = validate_shader(_write(tmp_path, data), "droid")
    assert not report.ok
    assert ("character_set", line) in {(d.rule, d.line) for d in report.errors}


def _fragment(body: str) -> ShaderSource:
    text = f"precision mediump float;\nvarying float v;\nvoid main() {{ {body} }}\n"
    return ShaderSource.from_text(text, "fragment", "deep.frag")


@pytest.mark.parametrize("depth", [100, 1000, MAX_EXPRESSION_DEPTH - 50])
def test_deep_parentheses_and_long_sums_within_the_limit_validate(depth):
    nested = "(" * depth + "v" + ")" * depth
    report = validate_sources(None, _fragment(f"gl_FragColor = vec4({nested});"), "droid")
    assert report.ok, [d.format() for d in report.errors]
    long_sum = " + ".join(["v"] * depth)
    report = validate_sources(None, _fragment(f"gl_FragColor = vec4({long_sum});"), "droid")
    assert report.ok and report.cycles_per_fragment > depth / 10


def test_nesting_past_the_limit_is_a_shader_error_naming_the_limit_and_file():
    depth = 3 * MAX_EXPRESSION_DEPTH
    for body in (
        "(" * depth + "v" + ")" * depth,
        " + ".join(["v"] * depth),
        "{" * depth + "}" * depth,
    ):
        with pytest.raises(ShaderError, match=r"deep\.frag.*MAX_EXPRESSION_DEPTH"):
            validate_sources(
                None, _fragment(f"float x = {body};" if body[0] != "{" else body), "droid"
            )


def test_structures_nested_past_the_type_limit_are_a_shader_error_naming_it():
    depth = MAX_TYPE_NESTING + 5
    decls = "struct S0 { float a; };\n" + "".join(
        f"struct S{i} {{ S{i - 1} a; }};\n" for i in range(1, depth)
    )
    text = (
        f"precision mediump float;\n{decls}uniform S{depth - 1} u;\n"
        + "void main() { gl_FragColor = vec4(u"
        + ".a" * depth
        + "); }\n"
    )
    with pytest.raises(ShaderError, match="MAX_TYPE_NESTING"):
        validate_sources(None, ShaderSource.from_text(text, "fragment", "nested.frag"), "droid")


def test_thousands_of_declarations_and_functions_validate():
    decls = "".join(f"float f{i}(float x) {{ return x + {i}.0; }}\n" for i in range(2000))
    text = f"precision mediump float;\n{decls}void main() {{ gl_FragColor = vec4(f1999(1.0)); }}\n"
    report = validate_sources(None, ShaderSource.from_text(text, "fragment", "many.frag"), "droid")
    assert report.ok


@settings(deadline=None, max_examples=25)
@given(st.lists(_GLSL_PIECES, max_size=60))
def test_the_driver_gives_a_verdict_on_any_token_soup(pieces):
    driver = require_gles_driver()
    verdict = driver.check(None, " ".join(pieces))
    assert verdict.outcome in ("pass", "compile_fail")
