"""Which check each verdict source owns, and where the real driver disagrees.

A program's verdict has three sources:

``glslang``
    The Khronos reference front end, on the preprocessed stage: the grammar, types,
    overloads, l-values, constant expressions, built-ins and their per-stage availability,
    default precision, the extension built-ins (``dFdx`` needs its ``#extension``), and the
    Appendix A §4 (loops) and §5 (indexing) limitations through its resource switches.
``project``
    The validator's own rules (:mod:`andar_py.glsl.preprocessor`, :mod:`andar_py.glsl.language`,
    :mod:`andar_py.glsl.checks`): the character set, comments and the whole preprocessor
    (§3.1-§3.5), ``#version`` / ``#extension``, recursion and ``main``, the cross-stage rules
    (varyings, invariance, uniforms), structures in signatures, and every device limit
    (Appendix A §7 packing, attributes, samplers, vertex texture fetch, fragment ``highp``,
    the device's extensions).
``driver``
    A real OpenGL ES implementation (:mod:`andar_py.glsl.driver`): a second opinion on the
    language only. It implements full GLSL ES 1.00 — it enforces neither Appendix A nor a 2010
    device's limits (its own are far larger) — so those rules are never compared with it.

:func:`compare` puts the driver's compile / link verdict beside the validator's *language*
verdict (the errors of rules in :data:`DRIVER_COMPARABLE`) and returns each disagreement.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from ..profiles.rules import Rule, Scope
from .driver import DriverVerdict
from .report import Phase, ProgramReport, Severity, outcome_of

__all__ = [
    "DRIVER_COMPARABLE",
    "OWNER",
    "Disagreement",
    "VerdictSource",
    "by_source",
    "compare",
]


class VerdictSource(str, enum.Enum):
    """Where a verdict comes from."""

    GLSLANG = "glslang"
    PROJECT = "project"
    DRIVER = "driver"


_GLSLANG_RULES = {
    Rule.GLSLANG,
    Rule.LOOP,
    Rule.INDEX,
    Rule.DEFAULT_PRECISION,
    Rule.EXTENSION_NOT_ENABLED,
    Rule.LOOKUP_STAGE,
    Rule.UNARY_OPERAND,
}
#: The source whose diagnostics carry each validator rule (GL-call rules belong to the
#: device layer and are not listed).
OWNER: dict[Rule, VerdictSource] = {
    r: (VerdictSource.GLSLANG if r in _GLSLANG_RULES else VerdictSource.PROJECT)
    for r in Rule
    if r.scope is not Scope.GL
}
# Diagnostic.rule is the rule's value; a value outside OWNER (a GL-call rule) is the project's
_OWNER_BY_VALUE: dict[str, VerdictSource] = {r.value: source for r, source in OWNER.items()}
#: The rules a driver is expected to agree with: the language itself, without Appendix A's
#: loop and indexing limitations (a full GLSL ES 1.00 driver need not enforce them) and
#: without the device limits (SHADER scope).
DRIVER_COMPARABLE = frozenset(
    r for r in Rule if r.scope is Scope.LANGUAGE and r not in (Rule.LOOP, Rule.INDEX)
)


@dataclass(frozen=True)
class Disagreement:
    """The driver and the validator's language rules give different verdicts.

    Attributes
    ----------
    stage : {"vertex", "fragment", "program"}
        ``"program"`` for the link step.
    validator, driver : str
        Each side's verdict: ``"compiles"`` / ``"does not compile"`` / ``"links"`` /
        ``"does not link"``.
    detail : str
        The validator's first error there, or the driver's log.
    """

    stage: str
    validator: str
    driver: str
    detail: str

    def format(self) -> str:
        return (
            f"{self.stage}: the validator says it {self.validator}, the driver says it "
            f"{self.driver} ({self.detail})"
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "stage": self.stage,
            "validator": self.validator,
            "driver": self.driver,
            "detail": self.detail,
        }


def compare(report: ProgramReport, verdict: DriverVerdict) -> tuple[Disagreement, ...]:
    """Each place where ``verdict`` and the validator's language verdict differ."""
    errors = [
        d
        for d in report.diagnostics
        if d.severity == Severity.ERROR.value and d.rule in DRIVER_COMPARABLE
    ]
    out: list[Disagreement] = []
    compiled_everywhere = True
    for stage_verdict in (verdict.vertex, verdict.fragment):
        if stage_verdict is None:
            continue
        stage = stage_verdict.stage
        mine = [d for d in errors if d.phase == Phase.COMPILE.value and d.stage == stage]
        if bool(mine) == stage_verdict.compiled:  # an error on one side only
            out.append(
                _disagreement(stage, not mine, stage_verdict.compiled, mine, stage_verdict.log)
            )
        compiled_everywhere &= stage_verdict.compiled and not mine
    if compiled_everywhere and verdict.linked is not None:
        mine = [d for d in errors if d.phase == Phase.LINK.value]
        if bool(mine) == verdict.linked:
            out.append(_disagreement("program", not mine, verdict.linked, mine, verdict.link_log))
    return tuple(out)


def _disagreement(stage: str, ours: bool, theirs: bool, mine: list[Any], log: str) -> Disagreement:
    verb = ("links", "does not link") if stage == "program" else ("compiles", "does not compile")
    if mine:
        detail = f"{mine[0].rule}: {mine[0].message}"
    else:
        first = next((ln for ln in log.splitlines() if ln.strip()), "")
        detail = f"driver log: {first}" if first else "the driver gave no log"
    return Disagreement(stage, verb[0] if ours else verb[1], verb[0] if theirs else verb[1], detail)


def by_source(report: ProgramReport) -> dict[str, str]:
    """Each source's own verdict on a program: ``{"glslang": ..., "project": ...,
    "driver": ...}``, each ``"pass"``, ``"compile_fail"`` or ``"link_fail"`` (``"driver"``
    only when the driver was asked)."""
    errors = [d for d in report.diagnostics if d.severity == Severity.ERROR.value]
    out = {
        source.value: outcome_of(
            [d for d in errors if _OWNER_BY_VALUE.get(d.rule, VerdictSource.PROJECT) is source]
        )
        for source in (VerdictSource.GLSLANG, VerdictSource.PROJECT)
    }
    if report.driver is not None:
        out[VerdictSource.DRIVER.value] = report.driver.outcome
    return out
