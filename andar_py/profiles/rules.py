"""Every rule a device profile or the GLSL ES 1.00 subset imposes, as one enum.

The same :class:`Rule` members name what strict mode refuses
(:class:`~andar_py.errors.ProfileViolation` ``.rule``), what emulate mode records as a trace
warning, what the shader validator reports (``Diagnostic.rule``) and what the docs list
(:func:`rules_table`). Each member carries its :class:`Scope`, the specification or limit it
comes from, and what the emulated device does when a program or a GL call breaks it.

Members are ``str`` subclasses, so ``Rule.NPOT_WRAP == "npot_wrap"`` and JSON output keeps the
plain names.
"""

from __future__ import annotations

import enum

__all__ = ["Rule", "Scope", "rules_table"]

# What emulate mode does with a program the device would not build: llvmpipe has the
# resources, so the frame is rendered and can be inspected, and the trace says what broke.
_RENDERS_ANYWAY = "emulate records it and renders anyway (the desktop driver has the resources)"
_RENDERS_ANYWAY_LINK = "link failure on the device; " + _RENDERS_ANYWAY


class Scope(enum.Enum):
    """Who checks a rule."""

    GL = "gl"  # a GL call on the DeviceContext (textures, framebuffers, draws)
    SHADER = "shader"  # a program against a profile's limits (validator and DeviceContext)
    LANGUAGE = "language"  # the GLSL ES 1.00 specification itself (validator only)


class Rule(str, enum.Enum):
    """One rule: ``value`` is its machine-readable name.

    Attributes
    ----------
    scope : Scope
    source : str
        The specification section or ``GL_MAX_*`` limit the rule comes from.
    emulate : str
        What the emulated device does when the rule is broken (``""`` for language rules,
        which have no device behaviour: the shader simply does not compile).
    """

    scope: Scope
    source: str
    emulate: str

    def __new__(cls, value: str, scope: Scope, source: str, emulate: str = "") -> Rule:
        member = str.__new__(cls, value)
        member._value_ = value
        member.scope = scope
        member.source = source
        member.emulate = emulate
        return member

    def __str__(self) -> str:
        return str(self.value)

    # --- GL calls (DeviceContext) ----------------------------------------------------------
    TEXTURE_SIZE = (
        "texture_size",
        Scope.GL,
        "GL_MAX_TEXTURE_SIZE",
        "GL_INVALID_VALUE: the texture gets no image, so it is incomplete and samples "
        "(0, 0, 0, 1); uploads are ignored",
    )
    CUBE_MAP_SIZE = (
        "cube_map_size",
        Scope.GL,
        "GL_MAX_CUBE_MAP_TEXTURE_SIZE",
        "GL_INVALID_VALUE: the cube map gets no image and samples (0, 0, 0, 1); uploads are "
        "ignored",
    )
    RENDERBUFFER_SIZE = (
        "renderbuffer_size",
        Scope.GL,
        "GL_MAX_RENDERBUFFER_SIZE",
        "GL_INVALID_VALUE, no storage: a framebuffer using it is incomplete; its clears and "
        "draws are dropped (GL_INVALID_FRAMEBUFFER_OPERATION)",
    )
    VIEWPORT_SIZE = (
        "viewport_size",
        Scope.GL,
        "GL_MAX_VIEWPORT_DIMS",
        "the viewport is clamped to MAX_VIEWPORT_DIMS",
    )
    NPOT_WRAP = (
        "npot_wrap",
        Scope.GL,
        "ES 2.0 §3.8.2 (NPOT textures: CLAMP_TO_EDGE only)",
        "the NPOT texture is incomplete and samples (0, 0, 0, 1): a black texture",
    )
    NPOT_MIPMAP = (
        "npot_mipmap",
        Scope.GL,
        "ES 2.0 §3.8.2 (NPOT textures: no mipmap filter)",
        "the NPOT texture is incomplete and samples (0, 0, 0, 1): a black texture",
    )
    NPOT_GENERATE_MIPMAP = (
        "npot_generate_mipmap",
        Scope.GL,
        "ES 2.0 §3.7.11 (GenerateMipmap on an NPOT texture)",
        "GL_INVALID_OPERATION: no mipmaps are made",
    )
    MIPMAP_INCOMPLETE = (
        "mipmap_incomplete",
        Scope.GL,
        "ES 2.0 §3.7.10 (texture completeness)",
        "a mipmap filter without mipmaps: the texture is incomplete and samples (0, 0, 0, 1)",
    )
    FORMAT_SAMPLE = (
        "format_sample",
        Scope.GL,
        "profile formats.color_sampleable / depth_sampleable",
        "the format cannot be a texture: no image, it samples (0, 0, 0, 1)",
    )
    FORMAT_FILTER = (
        "format_filter",
        Scope.GL,
        "profile formats.color_filterable (OES_texture_*_linear)",
        "LINEAR on a float format without *_linear: the texture is incomplete and samples "
        "(0, 0, 0, 1)",
    )
    FORMAT_RENDER = (
        "format_render",
        Scope.GL,
        "profile formats.color_renderable / depth_renderable",
        "the framebuffer is incomplete (GL_FRAMEBUFFER_UNSUPPORTED), or a renderbuffer has no "
        "storage: its clears and draws are dropped",
    )
    DEPTH_TEXTURE = (
        "depth_texture",
        Scope.GL,
        "GL_OES_depth_texture",
        "rendering depth into it works, sampling it gives solid black (0, 0, 0, 1): the "
        "paper's refraction result",
    )
    DEPTH_RENDERBUFFER_BITS = (
        "depth_renderbuffer_bits",
        Scope.GL,
        "profile depth.renderbuffer_bits (GL_OES_depth24)",
        "GL_INVALID_ENUM, no storage: a framebuffer using it is incomplete; its clears and "
        "draws are dropped",
    )
    FEEDBACK_LOOP = (
        "feedback_loop",
        Scope.GL,
        "ES 2.0 §4.4.3 (sampling a texture attached to the bound framebuffer)",
        "undefined: the draw samples the texture's previous contents (what a tiler does), "
        "from a copy taken before the draw",
    )
    TEXTURE_UNITS = (
        "texture_units",
        Scope.GL,
        "GL_MAX_TEXTURE_IMAGE_UNITS",
        "more textures bound than units: the extra ones sample (0, 0, 0, 1)",
    )
    ELEMENT_INDEX_UINT = (
        "element_index_uint",
        Scope.GL,
        "GL_OES_element_index_uint",
        "32-bit indices: GL_INVALID_ENUM, draws of that geometry do nothing",
    )

    # --- programs against a profile's limits (validator; DeviceContext.program) ---------------
    UNIFORM_PACKING = (
        "uniform_packing",
        Scope.SHADER,
        "GLSL ES 1.00 Appendix A §7; GL_MAX_VERTEX/FRAGMENT_UNIFORM_VECTORS",
        _RENDERS_ANYWAY_LINK,
    )
    VARYING_PACKING = (
        "varying_packing",
        Scope.SHADER,
        "GLSL ES 1.00 Appendix A §7; GL_MAX_VARYING_VECTORS",
        _RENDERS_ANYWAY_LINK,
    )
    ATTRIBUTE_COUNT = (
        "attribute_count",
        Scope.SHADER,
        "GL_MAX_VERTEX_ATTRIBS",
        _RENDERS_ANYWAY_LINK,
    )
    SAMPLER_COUNT = (
        "sampler_count",
        Scope.SHADER,
        "GL_MAX_TEXTURE_IMAGE_UNITS / GL_MAX_VERTEX_TEXTURE_IMAGE_UNITS per stage",
        _RENDERS_ANYWAY_LINK,
    )
    COMBINED_SAMPLER_COUNT = (
        "combined_sampler_count",
        Scope.SHADER,
        "GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS",
        _RENDERS_ANYWAY_LINK,
    )
    VERTEX_TEXTURE_FETCH = (
        "vertex_texture_fetch",
        Scope.SHADER,
        "GL_MAX_VERTEX_TEXTURE_IMAGE_UNITS = 0",
        "compile or link failure on the device; " + _RENDERS_ANYWAY,
    )
    FRAGMENT_HIGHP = (
        "fragment_highp",
        Scope.SHADER,
        "GLSL ES 1.00 §4.5.4 (highp optional in fragment shaders); profile precision",
        "compile failure on the device; " + _RENDERS_ANYWAY,
    )
    EXTENSION_UNSUPPORTED = (
        "extension_unsupported",
        Scope.SHADER,
        "GLSL ES 1.00 §3.4 (#extension ... : require); profile extensions",
        "compile failure on the device; " + _RENDERS_ANYWAY,
    )

    # --- the GLSL ES 1.00 language (validator) ------------------------------------------------
    GLSLANG = ("glslang", Scope.LANGUAGE, "glslang (syntax, types, semantics)")
    VERSION = ("version", Scope.LANGUAGE, "GLSL ES 1.00 §3.4 (#version)")
    LOOP = ("appendix_a_loop", Scope.LANGUAGE, "GLSL ES 1.00 Appendix A §4 (loops)")
    INDEX = ("appendix_a_index", Scope.LANGUAGE, "GLSL ES 1.00 Appendix A §5 (indexing)")
    DEFAULT_PRECISION = (
        "default_precision",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §4.5.3 (no default float precision in fragment shaders)",
    )
    EXTENSION_NOT_ENABLED = (
        "extension_not_enabled",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §3.4 (an extension's built-ins need #extension)",
    )
    EXTENSION_UNKNOWN = (
        "extension_unknown",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §3.4 (an unknown extension warns unless required)",
    )
    RECURSION = ("recursion", Scope.LANGUAGE, "GLSL ES 1.00 §6.1 (no recursion)")
    PARAMETER_HIDDEN = (
        "parameter_hidden",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §4.2.2 (a function body is a scope nested inside its definition; GLSL ES "
        "3.00 §4.2.2 makes them one scope) — a portability warning, never an error",
    )
    ENTRY_POINT = ("entry_point", Scope.LANGUAGE, "GLSL ES 1.00 §2.1 (main)")
    LINK = ("link", Scope.LANGUAGE, "GLSL ES 1.00 §2.2 / ES 2.0 §2.10.3 (linking)")
    VARYING_TYPE = (
        "varying_type",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §4.3.5 (a varying has the same type in both stages)",
    )
    VARYING_UNDECLARED = (
        "varying_undeclared",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §4.3.5 (a varying read by the fragment shader is declared by the vertex "
        "shader)",
    )
    LOOKUP_STAGE = (
        "lookup_stage",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §8.7 (lookups and built-ins per stage)",
    )
    CHARACTER_SET = (
        "character_set",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §3.1 (the source character set is a subset of ASCII)",
    )
    COMMENT = ("comment", Scope.LANGUAGE, "GLSL ES 1.00 §3.5 (comments)")
    PREPROCESSOR = (
        "preprocessor",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §3.4 (directives, macros, conditionals, #line, #error)",
    )
    RESERVED_MACRO = (
        "reserved_macro",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §3.4 (GL_ macro names and the predefined macros are reserved; names "
        "with __ are reserved for future use)",
    )
    EXTENSION_DIRECTIVE = (
        "extension_directive",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §3.4 (#extension syntax, behaviors, and placement before any other token)",
    )
    INVARIANCE = (
        "invariance",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §4.6.1, §4.6.4 (invariant qualifiers, and their match across the stages)",
    )
    UNIFORM_MISMATCH = (
        "uniform_mismatch",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §4.2.4, §4.3.4 (a uniform has one type and precision in both stages)",
    )
    STRUCT_IN_SIGNATURE = (
        "struct_in_signature",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §6.1.1 (no structure declarations in parameter or return types)",
    )
    FRAGMENT_OUTPUTS = (
        "fragment_outputs",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §7.2 (a fragment shader assigns gl_FragColor or gl_FragData, not both)",
    )
    UNARY_OPERAND = (
        "unary_operand",
        Scope.LANGUAGE,
        "GLSL ES 1.00 §5.7, §5.9 (unary + - ++ -- take int or float values, never a structure)",
    )


def rules_table(scope: Scope | None = None) -> str:
    """The rules (of one ``scope``, or all) as a reST table: name, source, emulate."""
    rows = [("rule", "source", "emulate")]
    rows += [
        (f"``{r.value}``", r.source, r.emulate or "-")
        for r in Rule
        if scope is None or r.scope is scope
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(3)]
    rule = "  ".join("=" * w for w in widths)
    lines = [rule, "  ".join(c.ljust(w) for c, w in zip(rows[0], widths)).rstrip(), rule]
    lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows[1:]]
    return "\n".join([*lines, rule])
