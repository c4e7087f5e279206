"""The checks of a program against a device profile that neither glslang nor a driver makes.

A desktop or modern mobile driver has room for far more than a 2010 GPU; glslang checks the
built-in constants but not the resources a program consumes. These checks read glslang's AST
(its ``Linker Objects`` and code) and the preprocessed tokens:

* Appendix A §7 packing of uniforms (per stage) and of varyings (with the built-in fragment
  inputs that count when used), :mod:`andar_py.glsl.packing`;
* attribute slots (``GL_MAX_VERTEX_ATTRIBS``; a ``matN`` takes N), sampler units per stage and
  combined (a sampler uniform shared by both stages is one unit);
* a texture lookup in the vertex stage where ``GL_MAX_VERTEX_TEXTURE_IMAGE_UNITS`` is 0;
* ``highp`` written in a fragment shader on a device without fragment ``highp`` (§4.5.4);
* ``#extension`` of an extension the device does not have (§3.4: an error for ``require``,
  a warning otherwise).

Only statically used variables count (Appendix A §7); samplers count as scalars in the
uniform packing, as in ANGLE.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..errors import ProfileError
from ..profiles.rules import Rule
from .ast import GlslType, StageAst, Variable
from .declarations import StageDeclarations
from .lexer import TokenKind
from .packing import PackItem, PackResult, expand, pack
from .preprocessor import Preprocessed
from .report import Collector, Phase, Severity

__all__ = [
    "KNOWN_SHADER_EXTENSIONS",
    "check_combined_samplers",
    "check_extensions",
    "check_highp",
    "check_stage_limits",
    "check_varying_packing",
    "check_vertex",
    "limit",
    "used",
]

#: OpenGL ES 2.0 extensions that add to GLSL ES 1.00 (Khronos registry): an ``#extension`` of a
#: name outside this list and the device's own list is reported as unknown, not as missing.
KNOWN_SHADER_EXTENSIONS = frozenset(
    {
        "GL_OES_standard_derivatives", "GL_OES_texture_3D", "GL_OES_EGL_image_external",
        "GL_EXT_shader_texture_lod", "GL_EXT_frag_depth", "GL_EXT_draw_buffers",
        "GL_NV_draw_buffers", "GL_EXT_shadow_samplers", "GL_NV_shadow_samplers_array",
        "GL_NV_shadow_samplers_cube", "GL_EXT_shader_framebuffer_fetch",
        "GL_NV_shader_framebuffer_fetch", "GL_ARM_shader_framebuffer_fetch",
        "GL_ARM_shader_framebuffer_fetch_depth_stencil", "GL_EXT_separate_shader_objects",
        "GL_EXT_blend_func_extended", "GL_APPLE_clip_distance",
        "GL_NV_EGL_stream_consumer_external",
        "GL_EXT_shader_non_constant_global_initializers", "GL_OES_fragment_precision_high",
    }
)  # fmt: skip

# Built-in fragment inputs that Appendix A §7 counts as varyings when used.
_BUILTIN_VARYINGS = {
    "gl_FragCoord": (4, 1),
    "gl_FrontFacing": (1, 1),
    "gl_PointCoord": (2, 1),
}


def limit(profile: Any, key: str) -> int:
    """``profile.limits[key]`` as an int; a profile without it is a ProfileError."""
    try:
        return int(profile.limits[key])
    except (KeyError, TypeError, ValueError):
        raise ProfileError(
            f"device profile {getattr(profile, 'name', profile)!r} has no limit {key!r}"
        ) from None


def used(ast: StageAst, storage: str) -> list[Variable]:
    """The stage's statically used variables of one storage class."""
    return [v for v in ast.variables if v.storage == storage and v.used]


def _where(decls: StageDeclarations | None, var: Variable) -> tuple[int, int] | None:
    """(string, line) of ``var``'s declaration, else of its first use."""
    if decls is not None:
        found = decls.find(var.name)
        if found is not None:
            return found.string, found.line
    return var.first_line if var.first_line != (0, 0) else None


def _pack_report(
    out: Collector,
    stage: str,
    decls: StageDeclarations | None,
    items: Sequence[tuple[Variable | None, list[PackItem]]],
    limit_value: int,
    limit_name: str,
    rule: Rule,
    what: str,
    phase: Phase = Phase.COMPILE,
) -> PackResult:
    flat = [it for _, group in items for it in group]
    result = pack(flat, limit_value)
    if not result.fits:
        owner = None
        for var, group in items:
            if any(it.name == result.failed for it in group):
                owner = var
        msg = (
            f"{what} need {result.rows_used} rows under the Appendix A §7 packing but "
            f"{limit_name} is {limit_value} on {out.profile.name!r}"
            + (f" ({result.failed!r} does not fit)" if result.failed else "")
        )
        loc = _where(decls, owner) if owner is not None else None
        out.add(stage, loc, rule, msg, phase=phase)
    return result


def sampler_units(var: Variable) -> int:
    return max(var.type.array, 1)


def check_stage_limits(
    out: Collector, stage: str, ast: StageAst, decls: StageDeclarations | None
) -> tuple[int, int]:
    """Uniform packing and sampler count of one stage; returns (uniform rows, samplers)."""
    profile = out.profile
    uniforms = used(ast, "uniform")
    if any(r == "gl_DepthRange" for r in ast.references):
        depth = GlslType(
            "struct",
            fields=(
                ("near", GlslType("float")),
                ("far", GlslType("float")),
                ("diff", GlslType("float")),
            ),
        )
        uniforms = [*uniforms, Variable("gl_DepthRange", depth, "uniform", True)]
    key = "MAX_VERTEX_UNIFORM_VECTORS" if stage == "vertex" else "MAX_FRAGMENT_UNIFORM_VECTORS"
    groups = [(v, expand(v.name, v.type)) for v in uniforms]
    result = _pack_report(
        out,
        stage,
        decls,
        groups,
        limit(profile, key),
        key,
        Rule.UNIFORM_PACKING,
        f"{stage} uniforms",
    )
    samplers = [v for v in uniforms if v.type.is_sampler]
    units = sum(sampler_units(v) for v in samplers)
    skey = "MAX_VERTEX_TEXTURE_IMAGE_UNITS" if stage == "vertex" else "MAX_TEXTURE_IMAGE_UNITS"
    slimit = limit(profile, skey)
    if units > slimit and not (stage == "vertex" and slimit == 0):
        over = samplers[-1]
        running = 0
        for v in samplers:
            running += sampler_units(v)
            if running > slimit:
                over = v
                break
        out.add(
            stage,
            _where(decls, over),
            Rule.SAMPLER_COUNT,
            f"{stage} shader uses {units} sampler units but {skey} is {slimit} on {profile.name!r}",
        )
    return result.rows_used, units


def check_vertex(out: Collector, ast: StageAst, decls: StageDeclarations | None) -> int:
    """Attribute slots and vertex texture fetch; returns the attribute slots used."""
    profile = out.profile
    slots = 0
    cap = limit(profile, "MAX_VERTEX_ATTRIBS")
    for v in used(ast, "attribute"):
        slots += max(v.type.cols, 1) * max(v.type.array, 1)
        if slots > cap:
            out.add(
                "vertex",
                _where(decls, v),
                Rule.ATTRIBUTE_COUNT,
                f"attribute {v.name!r} is slot {slots} but MAX_VERTEX_ATTRIBS is {cap} on "
                f"{profile.name!r}",
                phase=Phase.LINK,
            )
            break
    if limit(profile, "MAX_VERTEX_TEXTURE_IMAGE_UNITS") == 0:
        seen = set()
        for top in ast.root.children:
            for node in top.walk():
                if node.op.startswith("texture") and (node.string, node.line) not in seen:
                    seen.add((node.string, node.line))
                    out.add(
                        "vertex",
                        (node.string, node.line),
                        Rule.VERTEX_TEXTURE_FETCH,
                        f"texture lookup in the vertex shader, but {profile.name!r} has "
                        f"MAX_VERTEX_TEXTURE_IMAGE_UNITS = 0 (no vertex texture fetch)",
                    )
    return slots


def check_varying_packing(
    out: Collector,
    stage: str,
    ast: StageAst,
    decls: StageDeclarations | None,
) -> int:
    """Appendix A §7 varying packing, counted on the fragment stage when there is one."""
    storage = "varying_in" if stage == "fragment" else "varying_out"
    items: list[tuple[Variable | None, list[PackItem]]] = [
        (v, expand(v.name, v.type)) for v in used(ast, storage)
    ]
    if storage == "varying_in":
        for name, (rows, _) in _BUILTIN_VARYINGS.items():
            if name in ast.references:
                base = "bool" if name == "gl_FrontFacing" else "float"
                items.append((None, [PackItem(name, GlslType(base, rows=rows))]))
    cap = limit(out.profile, "MAX_VARYING_VECTORS")
    result = _pack_report(
        out,
        stage,
        decls,
        items,
        cap,
        "MAX_VARYING_VECTORS",
        Rule.VARYING_PACKING,
        "varyings",
        Phase.LINK,
    )
    return result.rows_used


def check_combined_samplers(
    out: Collector,
    samplers: dict[str, int],
    vs: StageAst | None,
    fs: StageAst | None,
    decls: dict[str, StageDeclarations],
) -> int:
    """``GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS``: a sampler shared by both stages is one unit."""
    names = {
        stage: {v.name for v in used(ast, "uniform") if v.type.is_sampler}
        for stage, ast in (("vertex", vs), ("fragment", fs))
        if ast is not None
    }
    combined = samplers["vertex"] + samplers["fragment"]
    for name in names.get("vertex", set()) & names.get("fragment", set()):
        for v in vs.variables if vs else ():
            if v.name == name:
                combined -= sampler_units(v)
    cap = limit(out.profile, "MAX_COMBINED_TEXTURE_IMAGE_UNITS")
    if combined > cap and not out.has(Rule.SAMPLER_COUNT):
        msg = (
            f"the program uses {combined} texture units but MAX_COMBINED_TEXTURE_IMAGE_UNITS "
            f"is {cap} on {out.profile.name!r}"
        )
        running = samplers["vertex"]
        culprit = None
        for v in used(fs, "uniform") if fs is not None else []:
            if v.type.is_sampler and v.name not in names.get("vertex", set()):
                running += sampler_units(v)
                if running > cap:
                    culprit = v
                    break
        if culprit is not None:
            out.add(
                "fragment",
                _where(decls.get("fragment"), culprit),
                Rule.COMBINED_SAMPLER_COUNT,
                msg,
                phase=Phase.LINK,
            )
        else:
            stage = "fragment" if "fragment" in out.sources else "vertex"
            out.add(stage, None, Rule.COMBINED_SAMPLER_COUNT, msg, phase=Phase.LINK)
    return combined


def check_highp(out: Collector, pp: Preprocessed) -> None:
    """``highp`` in the fragment stage of a device without fragment highp (§4.5.4).

    Only what the shader writes counts (built-ins such as ``gl_DepthRange`` are highp in
    glslang's fragment stage whatever the device); the tokens are the preprocessed ones, so a
    ``highp`` behind ``#ifdef GL_FRAGMENT_PRECISION_HIGH`` does not count where the macro is
    not defined.
    """
    if out.profile.fragment_highp:
        return
    msg = (
        f"highp in the fragment shader, but {out.profile.name!r} has no fragment highp "
        f"(put it behind #ifdef GL_FRAGMENT_PRECISION_HIGH)"
    )
    seen: set[tuple[int, int]] = set()
    for tok in pp.tokens:
        if tok.kind is TokenKind.IDENT and tok.text == "highp":
            loc = (tok.string, tok.line)
            if loc not in seen and len(seen) < 8:
                seen.add(loc)
                out.add("fragment", loc, Rule.FRAGMENT_HIGHP, msg)


def check_extensions(out: Collector, stage: str, pp: Preprocessed) -> None:
    """``#extension`` of an extension the device lacks (§3.4 behaviours)."""
    exts = set(out.profile.extensions)
    for ext in pp.extensions:
        if ext.name == "all" or ext.name in exts or ext.behavior == "disable":
            continue
        at = (ext.string, ext.line)
        if ext.name in KNOWN_SHADER_EXTENSIONS:
            rule = Rule.EXTENSION_UNSUPPORTED
            msg = (
                f"#extension {ext.name} : {ext.behavior}, but {out.profile.name!r} does not have "
                f"{ext.name} (guard it with #ifdef {ext.name})"
            )
        else:
            rule = Rule.EXTENSION_UNKNOWN
            msg = (
                f"#extension {ext.name} : {ext.behavior}: no OpenGL ES 2.0 extension of that name "
                f"adds to GLSL ES 1.00, and {out.profile.name!r} does not list it"
            )
        if ext.behavior == "require":
            out.add(stage, at, rule, msg + " (§3.4: an error when required)")
        else:
            out.add(
                stage,
                at,
                rule,
                msg + "; §3.4 makes this a warning, and the extension's features stay disabled",
                Severity.WARNING,
            )
