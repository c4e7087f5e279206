"""Every GL-call and shader-limit rule of the Rule enum: documented, and exercised in both modes.

Each rule has one trigger below, run once in strict mode (ProfileViolation naming the Rule)
and once in emulate mode (the Rule in the trace's warnings). The detailed consequences of
each rule in emulate mode (black samples, dropped draws, clamped viewports...) are tested in
test_gles_rules.py; here the point is that none is missing.
"""

from __future__ import annotations

import ast
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import andar_py.device.gles as gles
from andar_py.device.gles import DeviceContext
from andar_py.errors import ProfileViolation
from andar_py.profiles.rules import Rule, Scope, rules_table

from .conftest import program, quad

DEVICE_RULES = [r for r in Rule if r.scope in (Scope.GL, Scope.SHADER)]
DEVICE_PACKAGE = Path(gles.__file__).resolve().parents[1]  # andar_py/device


def _feedback_loop(dc) -> None:
    tex = dc.texture("target", (64, 48), 4)
    dc.bind_framebuffer(dc.framebuffer("fb", color=tex))
    prog = program(dc, "quad.vert", "sample.frag")
    dc.draw(prog, quad(dc), textures={"u_tex": tex}, mode="triangle_strip")


def _texture_units(dc) -> None:
    prog = program(dc, "quad.vert", "sample.frag")
    texes = {f"u_extra{i}": dc.texture(f"t{i}", (4, 4), 4) for i in range(9)}
    dc.draw(prog, quad(dc), textures=texes, mode="triangle_strip")


def _uint_indices(dc) -> None:
    pos = np.zeros((70000, 2), np.float32)
    dc.geometry("big", {"a_position": pos}, indices=np.array([0, 1, 69999]))


def _half_float_target(dc) -> None:
    tex = dc.texture("h", (16, 16), 4, dtype="f2", min_filter="nearest", mag_filter="nearest")
    dc.framebuffer("fb", color=tex)


#: rule -> (profile, screen size, what breaks it on that profile)
TRIGGERS: dict[Rule, tuple[str, tuple[int, int], Callable[[DeviceContext], object]]] = {
    Rule.TEXTURE_SIZE: ("droid", (64, 48), lambda dc: dc.texture("huge", (4096, 16), 3)),
    Rule.CUBE_MAP_SIZE: ("es2-minimum", (32, 32), lambda dc: dc.cube_map("env", 32)),
    Rule.RENDERBUFFER_SIZE: (
        "es2-minimum",
        (32, 32),
        lambda dc: dc.renderbuffer("rb", (8, 8), depth=True),
    ),
    Rule.VIEWPORT_SIZE: ("droid", (64, 48), lambda dc: dc.framebuffer("wide", size=(4096, 8))),
    Rule.NPOT_WRAP: ("droid", (64, 48), lambda dc: dc.texture("c", (40, 30), 3, wrap="repeat")),
    Rule.NPOT_MIPMAP: (
        "xoom",
        (64, 48),
        lambda dc: dc.texture("c", (40, 30), 3, min_filter="linear_mipmap_linear"),
    ),
    Rule.NPOT_GENERATE_MIPMAP: (
        "xoom",
        (64, 48),
        lambda dc: dc.texture("c", (40, 30), 3, mipmap=True),
    ),
    Rule.MIPMAP_INCOMPLETE: (
        "xoom",
        (64, 48),
        lambda dc: dc.texture("t", (32, 32), 4, min_filter="nearest_mipmap_nearest"),
    ),
    Rule.FORMAT_SAMPLE: ("es2-minimum", (32, 32), lambda dc: dc.texture("f", (16, 16), dtype="f4")),
    Rule.FORMAT_FILTER: ("xoom", (64, 48), lambda dc: dc.texture("h", (16, 16), 4, dtype="f2")),
    Rule.FORMAT_RENDER: ("xoom", (64, 48), _half_float_target),
    Rule.DEPTH_TEXTURE: ("xoom", (64, 48), lambda dc: dc.depth_texture("front", (64, 48))),
    Rule.DEPTH_RENDERBUFFER_BITS: (
        "xoom",
        (64, 48),
        lambda dc: dc.renderbuffer("z", (16, 16), depth=True, bits=24),
    ),
    Rule.FEEDBACK_LOOP: ("droid", (64, 48), _feedback_loop),
    Rule.TEXTURE_UNITS: ("es2-minimum", (32, 32), _texture_units),
    Rule.ELEMENT_INDEX_UINT: ("xoom", (64, 48), _uint_indices),
    Rule.UNIFORM_PACKING: ("droid", (64, 48), lambda dc: program(dc, "quad.vert", "uniforms.frag")),
    Rule.VARYING_PACKING: (
        "droid",
        (64, 48),
        lambda dc: program(dc, "varyings.vert", "varyings.frag"),
    ),
    Rule.ATTRIBUTE_COUNT: (
        "es2-minimum",
        (32, 32),
        lambda dc: program(dc, "attributes.vert", "sample.frag"),
    ),
    Rule.SAMPLER_COUNT: (
        "es2-minimum",
        (32, 32),
        lambda dc: program(dc, "quad.vert", "samplers.frag"),
    ),
    Rule.COMBINED_SAMPLER_COUNT: (
        "droid",
        (64, 48),
        lambda dc: program(dc, "combined.vert", "combined.frag"),
    ),
    Rule.VERTEX_TEXTURE_FETCH: (
        "xoom",
        (64, 48),
        lambda dc: program(dc, "fetch.vert", "sample.frag"),
    ),
    Rule.FRAGMENT_HIGHP: ("xoom", (64, 48), lambda dc: program(dc, "quad.vert", "highp.frag")),
    Rule.EXTENSION_UNSUPPORTED: (
        "xoom",
        (64, 48),
        lambda dc: program(dc, "quad.vert", "derivatives.frag"),
    ),
}


def test_every_gl_and_shader_rule_has_a_trigger():
    assert set(TRIGGERS) == set(DEVICE_RULES)


@pytest.mark.parametrize("rule", DEVICE_RULES, ids=str)
def test_strict_mode_raises_the_rule(make_dc, rule):
    profile, size, trigger = TRIGGERS[rule]
    dc = make_dc(profile, "strict", size=size)
    with pytest.raises(ProfileViolation, match=f"rule '{rule.value}'") as exc:
        trigger(dc)
    assert exc.value.rule is rule and exc.value.profile == profile


@pytest.mark.parametrize("rule", DEVICE_RULES, ids=str)
def test_emulate_mode_records_the_rule_in_the_trace(make_dc, rule):
    profile, size, trigger = TRIGGERS[rule]
    dc = make_dc(profile, "emulate", size=size)
    trigger(dc)
    warned = [w.rule for w in dc.trace.warnings]
    assert rule in warned
    assert all(isinstance(r, Rule) for r in warned), warned


@pytest.mark.parametrize("rule", DEVICE_RULES, ids=str)
def test_each_rule_is_documented_with_what_the_device_does(rule):
    assert rule.emulate and rule.source
    assert f"``{rule.value}``" in (gles.__doc__ or "")


def test_the_module_docs_table_is_the_rule_enum():
    doc = gles.__doc__ or ""
    assert rules_table(Scope.GL) in doc and rules_table(Scope.SHADER) in doc
    assert gles.rules_doc() in doc


def _code_strings(path: Path) -> list[tuple[int, str]]:
    """String constants of a module with their lines, outside docstrings and outside the
    resource kinds of trace ``create`` events (``"depth_texture"`` names an object there)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                skipped.add(id(body[0].value))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.args:
            if node.func.attr == "create":
                skipped.add(id(node.args[0]))
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant)
        and isinstance(node.value, str)
        and id(node) not in skipped
    ]


def test_the_device_layer_names_rules_only_through_the_enum():
    names = {r.value for r in Rule}
    bare = [
        f"{path.relative_to(DEVICE_PACKAGE)}:{line}: {value!r}"
        for path in sorted(DEVICE_PACKAGE.rglob("*.py"))
        for line, value in _code_strings(path)
        if value in names
    ]
    assert bare == []


def test_warn_accepts_rule_names_and_refuses_others(make_dc):
    from andar_py.errors import ConfigError

    dc = make_dc("droid")
    dc.warn("npot_wrap", "my_call()", "my detail")
    assert dc.trace.warnings[-1].rule is Rule.NPOT_WRAP
    with pytest.raises(ConfigError, match="rule must be a device rule"):
        dc.warn("glslang", "my_call()", "a language rule is not a device rule")
    with pytest.raises(ConfigError, match="rule must be a device rule"):
        dc.warn("texture_too_big", "my_call()", "no such rule")
