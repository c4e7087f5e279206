"""What glslang is given: the preprocessed tokens with their lines, and the three rewrites where
glslang's rule is not GLSL ES 1.00's (reserved words, prefix loop steps, unary plus, sequences
in constant expressions)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from andar_py.errors import ShaderError
from andar_py.glsl import _tool
from andar_py.glsl.glslang import GLSLANG_RESERVED, glslang_input, scratch
from andar_py.glsl.preprocessor import preprocess
from andar_py.glsl.source import ShaderSource
from andar_py.glsl.validate import validate_sources
from andar_py.limits import MAX_EXPRESSION_DEPTH
from andar_py.profiles import load_profile

PROFILE = load_profile("droid")
# every keyword glslang 13 knows (its scanner's keyword map and reserved set) that GLSL ES 1.00
# section 3.7 does not make a keyword or a reserved word
CANDIDATES = """buffer shared coherent restrict readonly writeonly atomic_uint layout centroid
smooth noperspective patch sample precise case subroutine uint uvec2 uvec3 uvec4 mat2x2 mat2x3
mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 dmat2 dmat3 dmat4 sampler1DArray
sampler1DArrayShadow isampler1D isampler1DArray usampler1D usampler1DArray sampler2DArray
sampler2DArrayShadow isampler2D isampler2DArray usampler2D usampler2DArray isampler2DRect
usampler2DRect sampler2DMS isampler2DMS usampler2DMS sampler2DMSArray isampler2DMSArray
usampler2DMSArray isampler3D usampler3D samplerCubeShadow isamplerCube usamplerCube
samplerCubeArray samplerCubeArrayShadow isamplerCubeArray usamplerCubeArray samplerBuffer
isamplerBuffer usamplerBuffer image1D image2D image3D imageCube imageBuffer image2DArray
imageCubeArray image2DMS common partition active resource filter texture2D textureCube
texture3D sampler samplerShadow subpassInput samplerExternalOES demote nonuniformEXT
devicecoherent nonprivate int64_t uint64_t int8_t int16_t float16_t f16vec2 rayPayloadEXT
hitAttributeEXT callableDataEXT accelerationStructureEXT rayQueryEXT shaderRecordEXT taskNV
perprimitiveNV perviewNV pervertexEXT fcoopmatNV coopmat hitObjectNV spirv_instruction
spirv_type spirv_literal tileImageEXT attachmentEXT""".split()


def _glslang_rejects(words: list[str]) -> set[str]:
    """The words raw glslang refuses as a float variable's name in an ES 1.00 shader."""
    folder = Path(scratch()) / "reserved-probe"
    folder.mkdir(exist_ok=True)
    names = []
    for i, word in enumerate(words):
        name = f"w{i}.frag"
        (folder / name).write_text(
            f"precision mediump float;\nfloat {word} = 1.0;\nvoid main() {{ gl_FragColor = "
            f"vec4({word}); }}\n"
        )
        names.append(name)
    _, out = _tool.run_glslang(names, cwd=folder)
    rejected, current = set(), None
    for line in out.splitlines():
        if re.fullmatch(r"w\d+\.frag", line):
            current = words[int(line[1:-5])]
        elif line.startswith("ERROR") and current is not None:
            rejected.add(current)
    return rejected


def test_the_renamed_words_are_exactly_those_glslang_wrongly_reserves_in_es_100():
    assert _glslang_rejects(CANDIDATES) == set(GLSLANG_RESERVED)


@pytest.mark.parametrize("word", sorted(GLSLANG_RESERVED))
def test_each_renamed_word_is_a_valid_es_100_identifier_for_the_validator(word):
    fs = ShaderSource.from_text(
        f"precision mediump float;\nfloat {word} = 1.0;\nvoid main() {{ gl_FragColor = "
        f"vec4({word}); }}\n",
        "fragment",
        "w.frag",
    )
    report = validate_sources(None, fs, PROFILE)
    assert report.ok, [d.format() for d in report.errors]


def test_messages_name_the_identifier_as_written_not_as_renamed():
    fs = ShaderSource.from_text(
        "precision mediump float;\nvoid main() { float case = 1.0; float case = 2.0; }\n",
        "fragment",
        "w.frag",
    )
    (error,) = validate_sources(None, fs, PROFILE).errors
    assert "'case'" in error.message and "andar" not in error.message


def _input(text: str, stage: str = "fragment"):
    pp = preprocess(text, name="t", macros={})
    return glslang_input(pp, stage, PROFILE, name="t")


def test_tokens_keep_their_source_string_and_line_through_line_directives():
    inp = _input("#define A 1.0\nprecision mediump float;\n\n#line 40 2\nfloat x = A;\n")
    assert "#line 2 0\nprecision mediump float ;" in inp.text
    assert "#line 40 2\nfloat x = 1.0 ;" in inp.text


def test_prefix_loop_steps_are_given_as_postfix_and_remembered():
    inp = _input("void f() { for (int i = 0; i < 4; ++i) {} for (int j = 4; j > 0; --j) {} }\n")
    assert "i ++ )" in inp.text and "j -- )" in inp.text
    assert inp.prefix_loops == ((0, 1), (0, 1))
    # a prefix step that is not the whole loop expression is left alone
    assert "++ i , j" in _input("void f() { for (int i = 0; i < 4; ++i, j) {} }\n").text


def test_unary_plus_is_given_as_double_minus_and_binary_plus_is_kept():
    inp = _input("float f(float a) { return +a + +(a) - a++ + 1.0; }\n")
    assert "return - - a + - - ( a ) - a ++ + 1.0 ;" in inp.text
    assert inp.unary_plus == frozenset({(0, 1)})


def test_constant_sequences_are_reduced_to_their_last_operand():
    inp = _input(
        "const float k = (1.0, 2.0);\nfloat a[(1, 3)];\nfloat f(float x) { return max(x, 1.0); }\n"
    )
    assert "const float k = ( 2.0 ) ;" in inp.text
    assert "float a [ ( 3 ) ] ;" in inp.text
    assert "max ( x , 1.0 )" in inp.text  # a call's arguments are not a sequence


def test_a_sequence_with_a_non_constant_operand_is_left_for_glslang_to_reject():
    inp = _input("uniform float u;\nconst float k = (u, 2.0);\n")
    assert "( u , 2.0 )" in inp.text


def test_nesting_beyond_the_documented_limit_is_a_shader_error_naming_it():
    terms = MAX_EXPRESSION_DEPTH + 10
    text = "float f(float a) { return " + " + ".join(["a"] * terms) + "; }\n"
    with pytest.raises(ShaderError, match="MAX_EXPRESSION_DEPTH"):
        _input(text)


def test_a_500_term_expression_validates():
    fs = ShaderSource.from_text(
        "precision mediump float;\nvarying float v;\nvoid main() { gl_FragColor = vec4("
        + " + ".join(["v"] * 500)
        + "); }\n",
        "fragment",
        "long.frag",
    )
    report = validate_sources(None, fs, PROFILE)
    assert report.ok and report.cycles_per_fragment > 0
