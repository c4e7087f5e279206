"""The GLSL ES 1.00 lexer and preprocessor (sections 3.1-3.5): tokens, directives, macros,
conditionals, #line, #version, #extension; limits and adversarial inputs."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.errors import ShaderError
from andar_py.glsl.lexer import TokenKind, lex
from andar_py.glsl.preprocessor import preprocess
from andar_py.limits import MAX_MACRO_NESTING, MAX_PREPROCESSED_TOKENS
from andar_py.profiles.rules import Rule


def _pp(text: str, **macros: str):
    return preprocess(text, name="t.frag", macros=macros)


def _texts(text: str, **macros: str) -> list[str]:
    out = _pp(text, **macros)
    assert out.ok, [m.message for m in out.messages]
    return [t.text for t in out.tokens]


def _errors(text: str, **macros: str) -> list[tuple[int, str, str]]:
    return [
        (m.line, m.rule.value, m.message)
        for m in _pp(text, **macros).messages
        if m.severity == "error"
    ]


# --------------------------------------------------------------------------- lexer


def test_comments_become_one_space_and_keep_the_line_numbers():
    (lines, notes, open_at) = lex("a /* x\ny */ b // c\nd")
    assert open_at is None and not notes
    assert [(t.text, t.line) for line in lines for t in line.tokens] == [
        ("a", 1),
        ("b", 2),
        ("d", 3),
    ]
    # the comment spanning lines 1-2 keeps "a" and "b" on one logical line
    assert [(line.first, line.last) for line in lines] == [(1, 2), (3, 3)]


def test_preprocessing_numbers_are_one_token_even_when_invalid():
    (lines, _, _) = lex("1.0f 0x1F 1e+5 .5 1.2.3")
    assert [t.text for t in lines[0].tokens] == ["1.0f", "0x1F", "1e+5", ".5", "1.2.3"]
    assert {t.kind for t in lines[0].tokens} == {TokenKind.NUMBER}


def test_characters_outside_the_set_are_other_tokens_and_notes_in_comments():
    (lines, notes, _) = lex("float $x; // caf\u00e9\n@")
    kinds = [(t.kind, t.text) for line in lines for t in line.tokens]
    assert (TokenKind.OTHER, "$") in kinds and (TokenKind.OTHER, "@") in kinds
    assert [(n.line, n.char) for n in notes] == [(1, "\u00e9")]


def test_carriage_returns_end_lines_as_section_3_1_says():
    (lines, _, _) = lex("a\r\nb\rc\nd")
    assert [t.line for line in lines for t in line.tokens] == [1, 2, 3, 4]


# --------------------------------------------------------------------------- macros


def test_object_and_function_like_macros_expand_as_cpp():
    text = "#define TWICE(x) ((x) * 2)\n#define N 3\nint a = TWICE(N + 1);\n"
    assert _texts(text) == ["int", "a", "=", "(", "(", "3", "+", "1", ")", "*", "2", ")", ";"]


def test_a_self_referencing_macro_stops_by_its_hide_set():
    assert _texts("#define A A B\n#define B A\nA\n") == ["A", "A"]


def test_a_function_like_macro_invocation_may_span_lines():
    assert _texts("#define F(a, b) a + b\nF(1,\n  2)\n") == ["1", "+", "2"]


def test_a_function_like_macro_name_without_arguments_is_not_expanded():
    assert _texts("#define F(a) a\nF + 1\n") == ["F", "+", "1"]


def test_text_before_a_redefinition_uses_the_earlier_definition():
    text = "#define V 1\nint a = V;\n#undef V\n#define V 2\nint b = V;\n"
    assert _texts(text) == ["int", "a", "=", "1", ";", "int", "b", "=", "2", ";"]


def test_identical_redefinition_passes_and_a_different_one_fails():
    assert _texts("#define F(a,b) (a+b)\n# define F( a, b ) (a+b)\nF(1,2)\n") == list("(1+2)")
    errors = _errors("#define V (A - 1)\n#define V (A- 1)\n")
    assert errors and "redefines 'V' differently" in errors[0][2]


def test_gl_prefixed_macro_names_are_reserved_errors_and_double_underscore_a_warning():
    assert _errors("#define GL_THING 1\n")[0][1] == Rule.RESERVED_MACRO.value
    out = _pp("#define MY__THING 1\n")
    assert out.ok
    assert [m.rule for m in out.messages] == [Rule.RESERVED_MACRO]


@pytest.mark.parametrize("name", ["__LINE__", "__FILE__", "__VERSION__", "GL_ES"])
def test_predefined_macros_cannot_be_undefined(name):
    assert f"#undef {name}" in _errors(f"#undef {name}\n")[0][2]


def test_line_and_file_follow_line_directives():
    assert _texts("__LINE__ __FILE__\n#line 20 3\n__LINE__ __FILE__\n") == ["1", "0", "20", "3"]


def test_the_line_after_a_line_directive_gets_its_number():
    out = _pp("#line 100\nint a;\n")
    assert {t.line for t in out.tokens} == {100}


@pytest.mark.parametrize(
    "line, message",
    [
        ("#line", "needs a line number"),
        ("#line 1.5", "not an integer"),
        ("#line 1 2 3", "unexpected '3'"),
    ],
)
def test_malformed_line_directives_are_errors(line, message):
    assert message in _errors(line + "\n")[0][2]


# --------------------------------------------------------------------------- conditionals


def test_undefined_names_are_errors_only_where_they_are_evaluated():
    assert _texts("#if 1 || UNDEFINED\nyes\n#endif\n") == ["yes"]
    assert _texts("#if 0 && UNDEFINED\nno\n#else\nyes\n#endif\n") == ["yes"]
    assert "undefined identifier 'UNDEFINED'" in _errors("#if 0 || UNDEFINED\n#endif\n")[0][2]
    assert "division by zero" in _errors("#if 1 / 0\n#endif\n")[0][2]
    assert _texts("#if 0 && (1 / 0)\n#else\nok\n#endif\n") == ["ok"]


def test_defined_takes_a_name_with_or_without_parentheses_and_is_not_expanded():
    text = "#define A B\n#if defined A && defined(A) && !defined B\nok\n#endif\n"
    assert _texts(text) == ["ok"]


@pytest.mark.parametrize(
    "expr, value",
    [
        ("(7 % 5) == 2", 1),
        ("1 << 4 == 16", 1),
        ("-1 < 0", 1),
        ("~0 == -1", 1),
        ("0x10 == 16", 1),
        ("010 == 8", 1),
        ("2 + 3 * 4 == 14", 1),
        ("!(1 && 0)", 1),
        ("3 / 2 == 1", 1),
        ("-7 / 2 == -3", 1),
    ],
)
def test_if_arithmetic_follows_the_section_3_4_table(expr, value):
    assert _texts(f"#if {expr}\nyes\n#else\nno\n#endif\n") == (["yes"] if value else ["no"])


@pytest.mark.parametrize(
    "text",
    [
        "#if\n#endif\n",
        "#if 1.0\n#endif\n",
        "#if ++1\n#endif\n",
        "#if (1\n#endif\n",
        "#if 1)\n#endif\n",
        "#ifdef\n#endif\n",
        "#ifdef A B\n#endif\n",
        "#else\n",
        "#endif\n",
        "#if 1\n#else\n#elif 1\n#endif\n",
        "#if 1\n#else\n#else\n#endif\n",
        "#if 1\n",
        "#if 1\n#endif x\n",
    ],
)
def test_malformed_conditionals_are_errors(text):
    assert _errors(text), text


def test_a_skipped_group_ignores_unknown_directives_and_stray_characters():
    assert _texts("#if 0\n#not_a_directive\n$ @ `\n#else\nok\n#endif\n") == ["ok"]


def test_unknown_directives_in_active_code_are_errors():
    assert "unknown preprocessor directive '#foo'" in _errors("#foo\n")[0][2]


def test_the_null_directive_and_pragmas_are_accepted_and_invariant_all_recorded():
    out = _pp(
        "#\n#pragma optimize(off)\n#pragma STDGL invariant(all)\n#pragma \u00a4\u00bd\nint a;\n"
    )
    assert out.ok and out.invariant_all == (0, 3)


def test_error_directive_fails_the_shader_with_its_text():
    assert _errors("#error not supported here\n")[0][2] == "#error not supported here"


# --------------------------------------------------------------------------- #version


def test_version_may_follow_comments_and_blank_lines_only():
    assert _pp("// c\n\n/* x */\n#version 100\nint a;\n").version == 100
    assert _errors("int a;\n#version 100\n")[0][1] == Rule.VERSION.value
    assert _errors("#define X 1\n#version 100\n")[0][1] == Rule.VERSION.value


@pytest.mark.parametrize(
    "line", ["#version 120", "#version 300 es", "#version 100 es", "#version", "#version 1.0"]
)
def test_only_version_100_is_accepted(line):
    assert _errors(line + "\n")[0][1] == Rule.VERSION.value


def test_a_shader_without_version_is_version_100():
    out = _pp("int a;\n")
    assert out.ok and out.version is None


# --------------------------------------------------------------------------- #extension


def test_extension_directives_are_recorded_without_macro_expansion():
    out = _pp("#define warn enable\n#extension all : warn\n#extension GL_X : enable\nint a;\n")
    assert out.ok
    assert [(e.name, e.behavior) for e in out.extensions] == [("all", "warn"), ("GL_X", "enable")]


@pytest.mark.parametrize(
    "line",
    [
        "#extension",
        "#extension all",
        "#extension all ;",
        "#extension all :",
        "#extension all : WARN",
        "#extension all : require",
        "#extension all : enable",
        "#extension 3 : warn",
    ],
)
def test_malformed_extension_directives_are_errors(line):
    assert _errors(line + "\n")[0][1] == Rule.EXTENSION_DIRECTIVE.value


def test_extension_after_a_non_preprocessor_token_is_an_error():
    assert _errors("int a;\n#extension all : warn\n")[0][1] == Rule.EXTENSION_DIRECTIVE.value


# --------------------------------------------------------------------------- characters, limits


def test_a_character_outside_the_set_in_code_is_an_error_naming_it():
    (line, rule, message) = _errors("float a;\nfloat b\u00e9;\n")[0]
    assert (line, rule) == (2, Rule.CHARACTER_SET.value) and "U+00E9" in message
    assert "NUL" in _errors("int a;\0\n")[0][2]


def test_an_unterminated_comment_is_an_error_at_its_start():
    assert _errors("int a;\n/* never\nclosed\n")[0][:2] == (2, Rule.COMMENT.value)


def test_exponential_macros_stop_at_the_documented_limit():
    text = "#define A0 x x\n" + "".join(f"#define A{i} A{i - 1} A{i - 1}\n" for i in range(1, 40))
    with pytest.raises(ShaderError, match="MAX_PREPROCESSED_TOKENS"):
        _pp(text + "A39\n")
    assert MAX_PREPROCESSED_TOKENS >= 100_000


def test_macro_arguments_nested_beyond_the_limit_raise_naming_it():
    depth = MAX_MACRO_NESTING + 5
    text = "#define F(x) x\n" + "F(" * depth + "1" + ")" * depth + "\n"
    with pytest.raises(ShaderError, match="MAX_MACRO_NESTING"):
        _pp(text)


def test_deeply_nested_conditionals_and_parentheses_are_handled_iteratively():
    depth = 5000
    text = "#if 1\n" * depth + "ok\n" + "#endif\n" * depth
    assert _texts(text) == ["ok"]
    text = "#if " + "(" * depth + "1" + ")" * depth + "\nok\n#endif\n"
    assert _texts(text) == ["ok"]


_PIECES = st.sampled_from(
    [
        "#",
        "#define",
        "#undef",
        "#if",
        "#ifdef",
        "#else",
        "#elif",
        "#endif",
        "#line",
        "#extension",
        "#version",
        "#pragma",
        "#error",
        "defined",
        "(",
        ")",
        ",",
        "A",
        "B",
        "F",
        "1",
        "0x1F",
        "1.0",
        "&&",
        "||",
        "+",
        "-",
        "/",
        "0",
        "/*",
        "*/",
        "//",
        "\n",
        " ",
        "__LINE__",
        ":",
        "all",
        "$",
        "\u00e9",
    ]
)


@given(st.lists(_PIECES, max_size=60))
def test_any_token_soup_gives_tokens_and_messages_never_an_exception(pieces):
    text = " ".join(pieces)
    out = _pp(text)
    assert all(m.severity in ("error", "warning", "info") for m in out.messages)
    assert all(t.kind is not TokenKind.OTHER for t in out.tokens) or not out.ok


@given(st.text(max_size=300))
def test_any_text_preprocesses_or_raises_a_limit_shader_error(text):
    try:
        out = _pp(text)
    except ShaderError as exc:
        assert "andar_py.limits" in str(exc)
        return
    assert isinstance(out.ok, bool)
