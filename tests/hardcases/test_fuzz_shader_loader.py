"""Fuzzing the shader loader: ``#include`` cycles, depth and syntax, bad defines, the manifest.

Only :class:`~andar_py.errors.ShaderError` (or FormatError for the manifest) may escape, naming
the file or the define; no include graph may recurse without bound or hang.
"""

from __future__ import annotations

import itertools
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from andar_py.errors import FormatError, ShaderError
from andar_py.render.programs import MAX_INCLUDE_DEPTH, load_manifest, load_source
from glsl_es import SHADER_DIR

from ._guards import only_andar_errors

_ROOT = Path(tempfile.mkdtemp(prefix="andar-fuzz-shaders-"))
_counter = itertools.count()

HEADER = "#version 100\nprecision mediump float;\n"
MAIN = "void main() { gl_FragColor = vec4(0.0); }\n"


def _fresh_dir() -> Path:
    d = _ROOT / f"case{next(_counter)}"
    (d / "include").mkdir(parents=True)
    return d


def _load(path: Path, defines=None, names: tuple[str, ...] = ()) -> object:
    out = only_andar_errors(load_source, path, defines, names=names or (path.name,))
    if not isinstance(out, ShaderError):
        assert not isinstance(out, Exception), f"{type(out).__name__}: {out}"
        assert out.text.startswith("#version 100"), "#version must stay line 1"
    return out


# --------------------------------------------------------------------------- include graphs


@given(
    st.integers(2, 12),  # files in the graph
    st.lists(st.tuples(st.integers(0, 11), st.integers(0, 11)), max_size=30),  # include edges
)
def test_any_include_graph_loads_or_names_the_cycle_or_depth(n, edges):
    d = _fresh_dir()
    names = [f"f{k}.glsl" for k in range(n)]
    body = {k: [] for k in range(n)}
    for a, b in edges:
        if a < n and b < n:
            body[a].append(f'#include "{names[b]}"')
    for k in range(n):
        (d / "include" / names[k]).write_text(
            "\n".join([*body[k], f"float g{k}() {{ return 1.0; }}"])
        )
    top = d / "top.frag"
    top.write_text(HEADER + '#include "f0.glsl"\n' + MAIN)
    out = _load(top)
    if isinstance(out, ShaderError):
        assert "cycle" in str(out) or "deeper than" in str(out), str(out)


@pytest.mark.parametrize(
    "depth", [MAX_INCLUDE_DEPTH - 1, MAX_INCLUDE_DEPTH, MAX_INCLUDE_DEPTH + 1, 60]
)
def test_include_chains_deeper_than_the_limit_raise_naming_the_chain(depth):
    d = _fresh_dir()
    for k in range(depth):
        nxt = f'#include "c{k + 1}.glsl"\n' if k + 1 < depth else ""
        (d / "include" / f"c{k}.glsl").write_text(nxt + f"float c{k}() {{ return 1.0; }}\n")
    top = d / "deep.frag"
    top.write_text(HEADER + '#include "c0.glsl"\n' + MAIN)
    out = _load(top)
    if depth <= MAX_INCLUDE_DEPTH:
        assert not isinstance(out, ShaderError), str(out)
        assert out.text.count("float c") == depth
    else:
        assert isinstance(out, ShaderError)
        assert "deeper than" in str(out) and "c0.glsl" in str(out)


@pytest.mark.parametrize(
    "graph",
    [
        {"a.glsl": ["a.glsl"]},
        {"a.glsl": ["b.glsl"], "b.glsl": ["a.glsl"]},
        {"a.glsl": ["b.glsl"], "b.glsl": ["c.glsl"], "c.glsl": ["a.glsl"]},
    ],
    ids=["self", "two", "three"],
)
def test_include_cycles_raise_shader_error_naming_the_chain(graph):
    d = _fresh_dir()
    for name, incs in graph.items():
        (d / "include" / name).write_text("".join(f'#include "{i}"\n' for i in incs))
    top = d / "cyc.frag"
    top.write_text(HEADER + '#include "a.glsl"\n' + MAIN)
    with pytest.raises(ShaderError, match=r"#include cycle: .*a\.glsl"):
        load_source(top)


def test_a_diamond_include_is_not_a_cycle():
    d = _fresh_dir()
    (d / "include" / "base.glsl").write_text("const float BASE = 1.0;\n")
    (d / "include" / "l.glsl").write_text('#include "base.glsl"\n')
    (d / "include" / "r.glsl").write_text('#include "base.glsl"\n')
    top = d / "diamond.frag"
    top.write_text(HEADER + '#include "l.glsl"\n#include "r.glsl"\n' + MAIN)
    src = load_source(top)
    assert src.text.count("const float BASE") == 2  # no include guard: the author's job


_include_args = st.one_of(
    st.text(max_size=30),
    st.sampled_from(
        [
            "",
            '"',
            '""',
            '"missing.glsl"',
            "<safe.glsl>",
            "safe.glsl",
            '"safe.glsl" trailing',
            '"../include/safe.glsl"',
            '"/etc/passwd"',
            '"include/../../x"',
            '"safe.glsl" // ok comment',
            '"a\x00b.glsl"',
        ]
    ),
)


@pytest.mark.parametrize("long_name", ["include", "shader"])
def test_an_over_long_shader_or_include_name_raises_shader_error(long_name):
    name = "x" * 300
    if long_name == "shader":
        with pytest.raises(ShaderError, match=r"xxxx"):
            load_source(name + ".frag")
        return
    d = _fresh_dir()
    top = d / "long.frag"
    top.write_text(HEADER + f'#include "{name}.glsl"\n' + MAIN)
    with pytest.raises(ShaderError, match=r"long\.frag:3"):
        load_source(top)


@given(_include_args)
def test_malformed_or_escaping_include_lines_raise_shader_error_naming_the_line(arg):
    d = _fresh_dir()
    top = d / "inc.frag"
    top.write_text(HEADER + f"#include {arg}\n" + MAIN)
    out = _load(top, names=("inc.frag",))
    if not isinstance(out, ShaderError):
        # the only argument that may load is a well-formed name of an include that exists
        assert "safe_normalize" in out.text


def test_an_include_that_is_not_utf8_raises_shader_error_naming_it():
    d = _fresh_dir()
    (d / "include" / "bin.glsl").write_bytes(b"\xff\xfe\x00float x;\n")
    top = d / "bin.frag"
    top.write_text(HEADER + '#include "bin.glsl"\n' + MAIN)
    with pytest.raises(ShaderError, match=r"bin\.glsl.*not UTF-8"):
        load_source(top)


@given(st.binary(max_size=200))
def test_random_bytes_as_a_shader_file_load_or_raise_shader_error(blob):
    d = _fresh_dir()
    top = d / "rand.frag"
    top.write_bytes(blob)
    out = only_andar_errors(load_source, top, names=("rand.frag",))
    assert isinstance(out, ShaderError) or out.stage == "fragment"


# --------------------------------------------------------------------------- defines

_define_names = st.one_of(
    st.text(max_size=12),
    st.sampled_from(["GL_ES", "GL_FOO", "A__B", "__X", "1ABC", "ok", "_", "A B", "é", ""]),
    st.integers(),
    st.none(),
)
_define_values = st.one_of(
    st.text(max_size=12),
    st.integers(-(2**70), 2**70),
    st.floats(),
    st.booleans(),
    st.none(),
    st.sampled_from(["1\n#version 300", "a\\", "// c", "/* c */", "\r"]),
    st.lists(st.integers(), max_size=2),
)


@given(st.dictionaries(_define_names, _define_values, max_size=5))
def test_fuzzed_define_sets_load_or_raise_shader_error_naming_the_define(defines):
    out = only_andar_errors(
        load_source, "reflection.frag", defines, names=("reflection.frag", "define")
    )
    if not isinstance(out, ShaderError):
        lines = out.text.splitlines()
        assert lines[0].startswith("#version 100")
        # every injected define is one line, right after #version
        for k, (name, _value) in enumerate(out.defines, start=1):
            assert lines[k].startswith(f"#define {name}")


def test_many_defines_stay_bounded_and_keep_version_first():
    defines = {f"D{k}": k for k in range(2000)}
    src = load_source("reflection.frag", defines)
    assert src.text.startswith("#version 100\n#define D0 0\n")


# --------------------------------------------------------------------------- manifest

_MANIFEST = yaml.safe_load((SHADER_DIR / "programs.yaml").read_text())


@st.composite
def mutated_manifests(draw):
    """The shipped manifest with one key path replaced by a fuzzed value."""
    doc = yaml.safe_load(yaml.safe_dump(_MANIFEST))
    programs = doc["programs"]
    name = draw(st.sampled_from(sorted(programs)))
    prog = programs[name]
    target = draw(st.sampled_from(["vertex", "fragment", "variants", "variant", "defines", "name"]))
    value = draw(
        st.one_of(
            st.none(),
            st.integers(),
            st.text(max_size=10),
            st.lists(st.text(max_size=5), max_size=3),
            st.dictionaries(st.text(max_size=5), st.integers(), max_size=3),
            st.sampled_from(["missing.frag", "reflect.vert", "../x.frag", "GL_OES_x"]),
        )
    )
    if target in ("vertex", "fragment", "variants"):
        prog[target] = value
    elif target == "variant":
        prog.setdefault("variants", [{}])
        prog["variants"] = [*list(prog["variants"] or []), value]
    elif target == "defines":
        prog["variants"] = [
            {"defines": value, "requires": draw(st.one_of(st.none(), _define_values))}
        ]
    else:
        programs[value if isinstance(value, str) else str(value)] = programs.pop(name)
    return doc


@given(mutated_manifests())
def test_mutated_manifests_load_or_raise_format_error_naming_the_key(doc):
    d = _fresh_dir()
    # the manifest checks shader files beside itself: link the shipped ones in
    for f in SHADER_DIR.iterdir():
        if f.suffix in (".vert", ".frag"):
            (d / f.name).symlink_to(f)
    mpath = d / "programs.yaml"
    mpath.write_text(yaml.safe_dump(doc))
    out = only_andar_errors(load_manifest, mpath, names=(str(mpath),))
    if isinstance(out, Exception):
        assert isinstance(out, FormatError), type(out).__name__
        assert "programs" in str(out) or "top level" in str(out)


@given(st.text(max_size=120))
def test_random_text_as_a_manifest_raises_format_error(text):
    d = _fresh_dir()
    mpath = d / "programs.yaml"
    mpath.write_text(text)
    out = only_andar_errors(load_manifest, mpath, names=(str(mpath),))
    assert isinstance(out, (dict, FormatError))
