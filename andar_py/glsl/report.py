"""What the validator reports: diagnostics, per-stage numbers, program and file reports.

These are plain values (frozen dataclasses) with their ``--json`` forms; nothing here runs
glslang or the driver.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..profiles.rules import Rule

if TYPE_CHECKING:
    from . import opcount
    from .driver import DriverVerdict
    from .verdicts import Disagreement

__all__ = [
    "Diagnostic",
    "Phase",
    "ProgramReport",
    "Rule",
    "Severity",
    "StageReport",
    "ValidationReport",
    "outcome_of",
]


class Severity(str, enum.Enum):
    """How bad a diagnostic is: an error fails validation, a warning or info does not."""

    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


class Phase(str, enum.Enum):
    """When a real GLES implementation reports the finding: compiling a stage, or linking."""

    COMPILE = "compile"
    LINK = "link"


@dataclass(frozen=True)
class Diagnostic:
    """One finding, located in the shader's own file and line.

    Attributes
    ----------
    file : str
        The file the line belongs to (an ``include/`` file for code that came from there).
    line : int
        1-based line in ``file``; 0 when the finding has no single line.
    severity : {"error", "warning", "info"}
    rule : str
        A :class:`Rule` value, e.g. ``"varying_packing"``.
    message : str
    phase : {"compile", "link"}
        ``"link"`` for what needs both stages (varyings, uniforms, invariance across stages).
    stage : {"vertex", "fragment", ""}
        The stage it was found in (``""`` when unknown).
    """

    file: str
    line: int
    severity: str
    rule: str
    message: str
    phase: str = Phase.COMPILE.value
    stage: str = ""

    def to_json(self) -> dict[str, Any]:
        """The ``andar validate --json`` form (file is given by the enclosing result)."""
        return {
            "file": self.file,
            "line": self.line,
            "severity": self.severity,
            "rule": self.rule,
            "message": self.message,
            "phase": self.phase,
            "stage": self.stage,
        }

    def format(self) -> str:
        """``file:line: severity rule: message``."""
        return f"{self.file}:{self.line}: {self.severity} {self.rule}: {self.message}"


def outcome_of(errors: Sequence[Diagnostic]) -> str:
    """The dEQP verdict of a set of errors: ``"pass"`` when there is none, ``"compile_fail"``
    when one is found compiling a stage, else ``"link_fail"``."""
    if not errors:
        return "pass"
    if any(d.phase == Phase.COMPILE.value for d in errors):
        return "compile_fail"
    return "link_fail"


@dataclass(frozen=True)
class StageReport:
    """Per-stage numbers of a checked program."""

    stage: str
    file: str
    uniform_vectors: int
    samplers: int
    cost: opcount.StageCost | None


@dataclass(frozen=True)
class ProgramReport:
    """Result of checking one vertex + fragment pair on one profile.

    Attributes
    ----------
    ok : bool
        No error-severity diagnostic.
    diagnostics : tuple of Diagnostic
    uniform_vectors : dict
        ``{"vertex": rows, "fragment": rows}`` used by the Appendix A §7 packing.
    varying_vectors : int
        Rows the varyings pack into.
    attributes : int
        Attribute slots (a ``mat4`` takes 4).
    samplers : dict
        ``{"vertex": n, "fragment": n, "combined": n}``.
    cycles_per_fragment, cycles_per_vertex : float
        Estimated cycles per pipe (:mod:`andar_py.glsl.opcount`).
    texture_lookups_per_fragment : float
    profile : str
    vertex, fragment : StageReport
    limits : dict
        The profile's ``GL_MAX_*`` values the program was checked against.
    driver : DriverVerdict or None
        The real driver's compile / link verdict, when it was asked
        (:mod:`andar_py.glsl.driver`).
    disagreements : tuple of Disagreement
        Where the driver and the validator's language rules disagree
        (:func:`andar_py.glsl.verdicts.compare`); empty without a driver verdict.
    """

    ok: bool
    diagnostics: tuple[Diagnostic, ...]
    uniform_vectors: dict[str, int]
    varying_vectors: int
    attributes: int
    samplers: dict[str, int]
    cycles_per_fragment: float
    cycles_per_vertex: float
    texture_lookups_per_fragment: float
    profile: str
    vertex: StageReport | None = None
    fragment: StageReport | None = None
    limits: dict[str, int] = field(default_factory=dict)
    driver: DriverVerdict | None = None
    disagreements: tuple[Disagreement, ...] = ()

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == Severity.ERROR.value)

    @property
    def outcome(self) -> str:
        """``"pass"``, ``"compile_fail"`` or ``"link_fail"`` (the dEQP vocabulary)."""
        return outcome_of(self.errors)


@dataclass(frozen=True)
class ValidationReport:
    """Result of checking one shader file (one stage) on one profile.

    The ``--json`` result of ``andar validate`` is :meth:`to_json`.
    """

    file: str
    stage: str
    device: str
    defines: dict[str, str]
    ok: bool
    diagnostics: tuple[Diagnostic, ...]
    uniform_vectors: int
    varying_vectors: int
    attributes: int
    samplers: int
    cycles_per_fragment: float | None
    cycles_per_vertex: float | None = None
    applicable: bool = True
    program: str | None = None
    driver: DriverVerdict | None = None
    disagreements: tuple[Disagreement, ...] = ()

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == Severity.ERROR.value)

    def to_json(self) -> dict[str, Any]:
        """The per-stage ``andar validate --json`` result (its keys are a stable contract;
        the program-level driver verdict is reported beside it, see the command)."""
        return {
            "file": self.file,
            "stage": self.stage,
            "device": self.device,
            "defines": dict(self.defines),
            "ok": self.ok,
            "diagnostics": [
                {
                    "line": d.line,
                    "severity": d.severity,
                    "rule": d.rule,
                    # the JSON form has no per-diagnostic file: name an included file here
                    "message": d.message
                    if d.file == self.file
                    else f"in {Path(d.file).name}: {d.message}",
                }
                for d in self.diagnostics
            ],
            "uniform_vectors": self.uniform_vectors,
            "varying_vectors": self.varying_vectors,
            "attributes": self.attributes,
            "samplers": self.samplers,
            "cycles_per_fragment": self.cycles_per_fragment,
        }


class Collector:
    """Accumulates the diagnostics of one program, mapping (string, line) to (file, line).

    Parameters
    ----------
    sources : mapping of stage to ShaderSource
        Each stage's source, whose ``origin`` maps a compiler location to a file and line.
    profile : DeviceProfile
    """

    def __init__(self, sources: Any, profile: Any) -> None:
        self.sources = sources
        self.profile = profile
        self.diags: list[Diagnostic] = []

    def add(
        self,
        stage: str,
        loc: tuple[int, int] | None,
        rule: Rule | str,
        message: str,
        severity: Severity = Severity.ERROR,
        phase: Phase = Phase.COMPILE,
    ) -> None:
        """Record a finding at compiler location ``loc`` = (source string, line) of ``stage``."""
        src = self.sources[stage]
        if loc is None or loc == (0, 0):
            file, line = src.path, 0
        else:
            file, line = src.origin(*loc)
        value = rule.value if isinstance(rule, Rule) else rule
        self.diags.append(
            Diagnostic(str(file), int(line), severity.value, value, message, phase.value, stage)
        )

    def has(self, rule: Rule) -> bool:
        return any(d.rule == rule.value for d in self.diags)

    def result(self) -> tuple[Diagnostic, ...]:
        """The diagnostics in order, each once."""
        return tuple(dict.fromkeys(self.diags))
