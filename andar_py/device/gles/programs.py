"""Programs on a DeviceContext: compiled by the desktop driver, judged by the shader validator.

The desktop compiler (llvmpipe) has far more resources than a 2010 GPU, so whether a program
would compile and link *on the device*, and what it costs per fragment, come from
:func:`andar_py.glsl.analyze_program` (glslang with the profile's limits, the Appendix A §7
packing, static op counts). There is no second opinion to fall back on: when the validator
cannot run (glslang missing or broken) or fails, :meth:`ProgramMixin.program` raises a
:class:`~andar_py.errors.ShaderError` saying what failed and how to fix it, rather than
pricing the frame with made-up numbers or naming different rules.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import moderngl

from ..._io import brief
from ...errors import ConfigError, ShaderError
from ...glsl._tool import INSTALL_HINT
from ...profiles.rules import Rule
from ._base import RULES_BY_NAME, DeviceBase
from .resources import Program

if TYPE_CHECKING:
    from ...glsl.source import ShaderSource

__all__ = ["ProgramMixin"]

_SAMPLER_GL_TYPES = (0x8B5E, 0x8B60)  # GL_SAMPLER_2D, GL_SAMPLER_CUBE


def _check_source(label: str, name: str, src: Any, stage: str) -> None:
    if getattr(src, "stage", None) != stage or not isinstance(getattr(src, "text", None), str):
        raise ConfigError(
            f"program {label!r}: {name} must be a {stage} ShaderSource "
            f"(andar_py.render.programs.load_source), got {brief(src)}",
            key=name,
            value=src,
        )


def _validator_failed(what: str, exc: BaseException) -> ShaderError:
    """The ShaderError for a validator that could not judge ``what`` (chained to ``exc``)."""
    reason = " ".join(str(exc).split()) or type(exc).__name__
    if not isinstance(exc, ShaderError):
        reason = f"{type(exc).__name__}: {reason}"
    return ShaderError(
        f"{what}: the shader validator (andar_py.glsl.analyze_program) failed, so the "
        f"program's device limits and cost are unknown: {reason}. If glslang is missing or "
        f"broken, (re)install it with: {INSTALL_HINT}; otherwise report the validator "
        "failure with this shader"
    )


def _cost(report: Any, attribute: str, what: str) -> float:
    value = getattr(report, attribute, None)
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        number = math.nan
    if not math.isfinite(number) or number < 0:
        raise _validator_failed(
            what, ValueError(f"its report has {attribute} = {brief(value)}, not a count >= 0")
        )
    return number


class ProgramMixin(DeviceBase):
    """program: compile, link, check on the profile, keep the static cost."""

    def program(self, label: str, vertex: ShaderSource, fragment: ShaderSource) -> Program:
        """Compile and link a program from two loaded sources (``andar_py.render.programs``).

        The program is checked on the profile by the shader validator
        (``andar_py.glsl.analyze_program``: precision, vertex texture fetch, §7 uniform /
        varying packing, attribute and sampler counts, extensions); its static
        ``cycles_per_fragment`` and texture lookups are kept for the trace.

        Raises
        ------
        ShaderError
            The desktop compiler rejected the source (with the file's own line numbers), or
            the validator could not run or failed (glslang missing: the message says how to
            install it).
        ProfileViolation
            strict: a rule the program breaks on this profile (``fragment_highp``,
            ``vertex_texture_fetch``, ``uniform_packing``, ``varying_packing``,
            ``attribute_count``, ``sampler_count``, ...).
        """
        self._live("program()")
        _check_source(str(label), "vertex", vertex, "vertex")
        _check_source(str(label), "fragment", fragment, "fragment")
        label = self._label(label)
        call = f"program({label!r}, {vertex.path.name}, {fragment.path.name})"
        try:
            prog_gl = self.ctx.program(vertex_shader=vertex.text, fragment_shader=fragment.text)
        except Exception as exc:  # moderngl reports compile and link logs as plain Exceptions
            raise ShaderError(
                f"program {label!r} ({vertex.path.name} + {fragment.path.name}) failed to "
                f"compile or link: {str(exc).strip()}"
            ) from exc
        self._own(prog_gl)
        report, problems = self._analyze(call, vertex, fragment)
        for rule, detail in problems:
            self._violate(rule, call, detail)
        samplers = tuple(
            name
            for name in prog_gl
            if isinstance(prog_gl[name], moderngl.Uniform)
            and getattr(prog_gl[name], "gl_type", 0) in _SAMPLER_GL_TYPES
        )
        self._builder.create("program", label)
        return Program(
            label,
            vertex,
            fragment,
            prog_gl,
            _cost(report, "cycles_per_fragment", call),
            _cost(report, "texture_lookups_per_fragment", call),
            report,
            tuple(rule for rule, _detail in problems),
            samplers,
        )

    def _analyze(
        self, call: str, vertex: ShaderSource, fragment: ShaderSource
    ) -> tuple[Any, list[tuple[Rule, str]]]:
        """The validator's report and the (rule, detail) of each error it found."""
        from ... import glsl  # looked up per call, so a test can swap the validator

        try:
            report = glsl.analyze_program(vertex, fragment, self.profile)
            diagnostics = tuple(report.diagnostics)
        except Exception as exc:
            raise _validator_failed(call, exc) from exc
        problems: list[tuple[Rule, str]] = []
        for d in diagnostics:
            try:
                if d.severity != "error":
                    continue
                rule = RULES_BY_NAME[d.rule]
                detail = f"{d.message} ({d.file}:{d.line})"
            except (AttributeError, KeyError, TypeError) as exc:
                raise _validator_failed(
                    call, ValueError(f"it reported a diagnostic with no known rule: {brief(d)}")
                ) from exc
            problems.append((rule, detail))
        return report, problems
