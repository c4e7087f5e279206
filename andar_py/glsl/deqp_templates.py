"""Building a dEQP case's program for GLSL ES 1.00, as dEQP's ``ShaderLibraryCase`` does.

:func:`specialize` fills a case's templates (``${DECLARATIONS}``, ``${OUTPUT}``, ...) and, for a
``both`` case, generates the companion stage: a vertex shader that passes each input through a
varying, or a fragment shader that compares each output with a ``ref_`` uniform through the
``isOk`` helpers. (Described from VK-GL-CTS ``modules/glshared/glsShaderLibraryCase.cpp`` and
``framework/opengl/gluShaderLibrary.cpp``; written here from that description.)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import FormatError

if TYPE_CHECKING:
    from .deqp import DeqpCase

__all__ = ["specialize"]

# comparison helpers dEQP declares for each output type (float-typed when the output arrives
# through a float varying, exact otherwise)
_FLOAT_COMPARE = {
    "bool": "bool isOk (float a, bool b) { return ((a > 0.5) == b); }",
    "bvec2": "bool isOk (vec2 a, bvec2 b) { return (greaterThan(a, vec2(0.5)) == b); }",
    "bvec3": "bool isOk (vec3 a, bvec3 b) { return (greaterThan(a, vec3(0.5)) == b); }",
    "bvec4": "bool isOk (vec4 a, bvec4 b) { return (greaterThan(a, vec4(0.5)) == b); }",
    "int": "bool isOk (float a, int b)  { float atemp = a+0.5; "
    "return (float(b) <= atemp && atemp <= float(b+1)); }",
    "ivec2": "bool isOk (vec2 a, ivec2 b) { return (ivec2(floor(a + 0.5)) == b); }",
    "ivec3": "bool isOk (vec3 a, ivec3 b) { return (ivec3(floor(a + 0.5)) == b); }",
    "ivec4": "bool isOk (vec4 a, ivec4 b) { return (ivec4(floor(a + 0.5)) == b); }",
    "uint": "bool isOk (float a, uint b) { float atemp = a+0.5; "
    "return (float(b) <= atemp && atemp <= float(b+1u)); }",
    "uvec2": "bool isOk (vec2 a, uvec2 b) { return (uvec2(floor(a + 0.5)) == b); }",
    "uvec3": "bool isOk (vec3 a, uvec3 b) { return (uvec3(floor(a + 0.5)) == b); }",
    "uvec4": "bool isOk (vec4 a, uvec4 b) { return (uvec4(floor(a + 0.5)) == b); }",
}
_EXACT_ORDER = (
    "bool", "bvec2", "bvec3", "bvec4", "int", "ivec2", "ivec3", "ivec4",
    "uint", "uvec2", "uvec3", "uvec4",
)  # fmt: skip
_FLOAT_EPS_COMPARE = {
    "float": "bool isOk (float a, float b, float eps) { return (abs(a-b) <= (eps*abs(b) + eps)); }",
    **{
        f"vec{n}": f"bool isOk (vec{n} a, vec{n} b, float eps) "
        "{ return all(lessThanEqual(abs(a-b), (eps*abs(b) + eps))); }"
        for n in (2, 3, 4)
    },
}
_MATRIX_ORDER = (
    "mat2", "mat2x3", "mat2x4", "mat3x2", "mat3", "mat3x4", "mat4x2", "mat4x3", "mat4",
)  # fmt: skip


def _matrix_compare(name: str) -> str:
    cols = int(name[3])
    rows = int(name[5]) if "x" in name else cols
    terms = [f"abs(a[{i}]-b[{i}])" for i in range(cols)]
    if cols == 2:
        diff = f"max({terms[0]}, {terms[1]})"
    elif cols == 3:
        diff = f"max(max({terms[0]}, {terms[1]}), {terms[2]})"
    else:
        diff = f"max(max({terms[0]}, {terms[1]}), max({terms[2]}, {terms[3]}))"
    return (
        f"bool isOk ({name} a, {name} b, float eps) {{ vec{rows} diff = {diff}; "
        f"return all(lessThanEqual(diff, vec{rows}(eps))); }}"
    )


def specialize(case: DeqpCase) -> tuple[str, str]:
    """(vertex, fragment) sources, specialised for GLSL ES 1.00 as dEQP's harness does.

    Raises
    ------
    FormatError
        A template names a parameter the harness does not fill for that stage.
    """
    if case.kind == "vertex_only":
        assert case.vertex_template is not None
        return _specialize_vertex(case, case.vertex_template), _generate_fragment(case)
    if case.kind == "fragment_only":
        assert case.fragment_template is not None
        return _generate_vertex(case), _specialize_fragment(case, case.fragment_template)
    assert case.vertex_template is not None and case.fragment_template is not None
    return (
        _fill(case, case.vertex_template, _complete_vertex_params(case), "vertex"),
        _fill(case, case.fragment_template, _complete_fragment_params(case), "fragment"),
    )


def _fill(case: DeqpCase, template: str, params: dict[str, str], stage: str) -> str:
    """``${NAME}``, ``${NAME:single-line}`` (new-lines become spaces, so the template's
    line numbers hold) and ``${NAME:opt}`` (empty when not defined), as dEQP's templates."""
    out, pos = [], 0
    while (start := template.find("${", pos)) >= 0:
        end = template.find("}", start)
        if end < 0:
            raise FormatError(
                f"{case.file}:{case.line}: case {case.name!r}: '${{' without '}}'",
                path=case.file,
            )
        out.append(template[pos:start])
        key, _, flag = template[start + 2 : end].partition(":")
        if flag not in ("", "single-line", "opt"):
            raise FormatError(
                f"{case.file}:{case.line}: case {case.name!r}: unknown template flag "
                f"{flag!r} in ${{{key}:{flag}}}",
                path=case.file,
                key=key,
            )
        if key in params:
            value = params[key]
            out.append(value.replace("\n", " ") if flag == "single-line" else value)
        elif flag != "opt":
            raise FormatError(
                f"{case.file}:{case.line}: case {case.name!r}: template parameter "
                f"${{{key}}} is not defined for the {stage} stage",
                path=case.file,
                key=key,
            )
        pos = end + 1
    out.append(template[pos:])
    return "".join(out)


def _compare_functions(case: DeqpCase, float_typed: bool) -> str:
    found = {v.type for v in case.of("output")}
    lines = []
    if float_typed:
        lines += [_FLOAT_COMPARE[t] for t in _EXACT_ORDER if t in found]
    else:
        lines += [
            f"bool isOk ({t} a, {t} b)   {{ return (a == b); }}" for t in _EXACT_ORDER if t in found
        ]
    lines += [_FLOAT_EPS_COMPARE[t] for t in ("float", "vec2", "vec3", "vec4") if t in found]
    lines += [_matrix_compare(t) for t in _MATRIX_ORDER if t in found]
    return "".join(line + "\n" for line in lines)


def _compare_op(case: DeqpCase, target: str, prefix: str) -> str:
    out = []
    for i, v in enumerate(case.of("output")):
        head = "bool RES = " if i == 0 else "RES = RES && "
        if v.scalar == "float":
            out.append(f"{head}isOk({v.name}, ref_{v.name}, 0.05);\n")
        else:
            out.append(f"{head}isOk({prefix}{v.name}, ref_{v.name});\n")
    if not out:
        return f"{target} = vec4(1.0);\n"
    return "".join(out) + f"{target} = vec4(RES, RES, RES, 1.0);\n"


def _generate_vertex(case: DeqpCase) -> str:
    lines = ["#version 100", "precision highp float;", "precision highp int;", ""]
    lines.append("attribute highp vec4 dEQP_Position;")
    for v in case.of("input"):
        lines.append(f"attribute {v.float_type} a_{v.name};")
        varying = v.name if v.scalar == "float" else f"v_{v.name}"
        lines.append(f"varying {v.float_type} {varying};")
    lines += ["", "void main()", "{", "\tgl_Position = dEQP_Position;"]
    for v in case.of("input"):
        varying = v.name if v.scalar == "float" else f"v_{v.name}"
        lines.append(f"\t{varying} = a_{v.name};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _generate_fragment(case: DeqpCase) -> str:
    text = "#version 100\nprecision mediump float;\nprecision mediump int;\n\n"
    text += _compare_functions(case, True) + "\n"
    for v in case.of("output"):
        varying = v.name if v.scalar == "float" else f"v_{v.name}"
        text += f"varying {v.float_type} {varying};\n"
        text += f"uniform {v.type} ref_{v.name};\n"
    text += "\nvoid main()\n{\n\t" + _compare_op(case, "gl_FragColor", "v_") + "}\n"
    return text


def _vertex_inputs(case: DeqpCase) -> tuple[str, str]:
    """(declarations, setup) of the tested vertex stage's inputs: ``dEQP_Position``, then a
    float-typed value as an attribute of its own name, any other through an ``a_`` attribute
    converted in the setup."""
    decl = "attribute highp vec4 dEQP_Position;\n"
    setup = ""
    for v in case.of("input"):
        if v.scalar == "float":
            decl += f"attribute {v.type} {v.name};\n"
        else:
            decl += f"attribute {v.float_type} a_{v.name};\n"
            setup += f"{v.type} {v.name} = {v.type}(a_{v.name});\n"
    return decl, setup


def _output_references(case: DeqpCase) -> str:
    """Each output of the tested fragment stage: its ``ref_`` uniform and its variable."""
    return "".join(
        f"uniform {v.type} ref_{v.name};\n{v.type} {v.name};\n" for v in case.of("output")
    )


def _specialize_vertex(case: DeqpCase, template: str) -> str:
    decl, setup = _vertex_inputs(case)
    output = "gl_Position = dEQP_Position;\n"
    for v in case.of("output"):
        if v.scalar == "float":
            decl += f"varying {v.float_type} {v.name};\n"
        else:
            decl += f"varying {v.float_type} v_{v.name};\n{v.type} {v.name};\n"
            output += f"v_{v.name} = {v.float_type}({v.name});\n"
    params = {
        "DECLARATIONS": decl,
        "SETUP": setup,
        "OUTPUT": output,
        "POSITION_FRAG_COLOR": "gl_Position",
    }
    return _fill(case, template, params, "vertex")


def _specialize_fragment(case: DeqpCase, template: str) -> str:
    decl = _compare_functions(case, False)
    setup = ""
    for v in case.of("input"):
        if v.scalar == "float":
            decl += f"varying {v.float_type} {v.name};\n"
        else:
            decl += f"varying {v.float_type} v_{v.name};\n"
            offset = " * 1.0025" if v.scalar == "int" else ""  # dEQP's interpolation margin
            setup += f"{v.type} {v.name} = {v.type}(v_{v.name}{offset});\n"
    decl += _output_references(case)
    params = {
        "DECLARATIONS": decl,
        "SETUP": setup,
        "OUTPUT": _compare_op(case, "gl_FragColor", ""),
        "POSITION_FRAG_COLOR": "gl_FragColor",
    }
    return _fill(case, template, params, "fragment")


def _uniform_declarations(case: DeqpCase) -> str:
    return "".join(f"uniform {v.type} {v.name};\n" for v in case.of("uniform") if "." not in v.name)


def _complete_vertex_params(case: DeqpCase) -> dict[str, str]:
    decl, setup = _vertex_inputs(case)
    decl += _uniform_declarations(case)
    return {
        "VERTEX_DECLARATIONS": decl,
        "VERTEX_SETUP": setup,
        "VERTEX_OUTPUT": "gl_Position = dEQP_Position;\n",
    }


def _complete_fragment_params(case: DeqpCase) -> dict[str, str]:
    decl = _compare_functions(case, False) + _output_references(case)
    decl += _uniform_declarations(case)
    return {
        "FRAGMENT_DECLARATIONS": decl,
        "FRAGMENT_OUTPUT": _compare_op(case, "gl_FragColor", ""),
        "FRAG_COLOR": "gl_FragColor",
    }
