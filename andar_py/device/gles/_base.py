"""What every part of a :class:`~andar_py.device.DeviceContext` shares.

The context is composed of one mixin per concern (textures, framebuffers, programs, draws,
the frame's lifecycle); each reads and writes the state declared here and reports rules and
binds framebuffers through the few primitives defined here, so that a rule is always handled
the same way: strict mode raises :class:`~andar_py.errors.ProfileViolation`, emulate mode
records a :class:`~andar_py.device.trace.TraceWarning` and lets the caller do what the
device did.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..._io import brief
from ...errors import ConfigError, ProfileViolation, RenderError
from ...profiles.rules import Rule, Scope
from ..trace import SCREEN, TraceBuilder
from .resources import CUBE_FACES, Framebuffer

if TYPE_CHECKING:
    from ...profiles import DeviceProfile

__all__ = [
    "DROPPED",
    "RULES_BY_NAME",
    "DeviceBase",
    "Mode",
    "check_choice",
    "check_face",
    "check_region",
    "check_size",
    "rule_of",
]


class Mode(str, enum.Enum):
    """How a :class:`DeviceContext` treats a call the device could not do."""

    STRICT = "strict"
    EMULATE = "emulate"


#: Every rule by its name (``RULES_BY_NAME["npot_wrap"] is Rule.NPOT_WRAP``); ``Rule(name)``
#: does the same lookup but does not type-check against Rule's four-argument ``__new__``.
RULES_BY_NAME: dict[str, Rule] = {r.value: r for r in Rule}
#: What the device does with a clear or draw into an incomplete framebuffer (ES 2.0 §4.4.5).
DROPPED = "the framebuffer is incomplete on the device: GL_INVALID_FRAMEBUFFER_OPERATION"


def check_size(name: str, size: Any) -> tuple[int, int]:
    """``size`` as (width, height) of two positive integers, else a ConfigError naming ``name``."""
    try:
        w, h = size
    except (TypeError, ValueError):
        raise ConfigError(
            f"{name} must be (width, height), got {brief(size)}", key=name, value=size
        ) from None
    if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in (w, h)):
        raise ConfigError(f"{name} must be two integers, got {brief(size)}", key=name, value=size)
    if w < 1 or h < 1:
        raise ConfigError(f"{name} must be positive, got {brief(size)}", key=name, value=size)
    return (int(w), int(h))


def check_choice(name: str, value: Any, allowed: Sequence[str]) -> str:
    """``value`` if it is one of ``allowed``, else a ConfigError naming ``name``."""
    if not isinstance(value, str) or value not in allowed:
        raise ConfigError(
            f"{name} must be one of {list(allowed)}, got {brief(value)}", key=name, value=value
        )
    return value


def check_face(face: Any) -> int:
    """A cube face as its GL index 0..5 (from 0..5 or ``"+x"``...``"-z"``), else ConfigError."""
    if isinstance(face, str) and face in CUBE_FACES:
        return CUBE_FACES.index(face)
    if isinstance(face, bool) or not isinstance(face, (int, np.integer)) or not 0 <= face < 6:
        raise ConfigError(
            f"face must be 0..5 or one of {list(CUBE_FACES)}, got {brief(face)}",
            key="face",
            value=face,
        )
    return int(face)


def check_region(name: str, region: Any, size: tuple[int, int]) -> tuple[int, int, int, int]:
    """``region`` as (x, y, w, h) integers inside a target of ``size``, else ConfigError."""
    try:
        x, y, w, h = region
    except (TypeError, ValueError):
        x = y = w = h = None
    values = (x, y, w, h)
    if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in values):
        raise ConfigError(
            f"{name} must be (x, y, width, height) integers, got {brief(region)}",
            key=name,
            value=region,
        )
    x, y, w, h = (int(v) for v in values)  # type: ignore[arg-type]
    if x < 0 or y < 0 or w < 1 or h < 1 or x + w > size[0] or y + h > size[1]:
        raise ConfigError(
            f"{name} {brief(region)} is not inside the {size[0]}x{size[1]} target",
            key=name,
            value=region,
        )
    return (x, y, w, h)


def rule_of(rule: Rule | str, scopes: tuple[Scope, ...] = (Scope.GL, Scope.SHADER)) -> Rule:
    """``rule`` as a :class:`Rule` of one of ``scopes`` (ConfigError for any other name)."""
    member = RULES_BY_NAME.get(rule) if isinstance(rule, str) else None
    if member is None or member.scope not in scopes:
        names = sorted(r.value for r in Rule if r.scope in scopes)
        raise ConfigError(
            f"rule must be a device rule (andar_py.profiles.rules.Rule), one of {names}; "
            f"got {brief(rule)}",
            key="rule",
            value=rule,
        )
    return member


class DeviceBase:
    """State and primitives shared by the DeviceContext mixins (see the module docstring)."""

    profile: DeviceProfile
    mode: Mode
    size: tuple[int, int]
    ctx: Any  # moderngl.Context
    screen: Framebuffer
    _bound: Framebuffer
    _builder: TraceBuilder
    _labels: set[str]
    _owned: list[Any]
    _released: bool
    # (event index, samples-passed query) of draws whose count is read with the trace
    _pending: list[tuple[int, Any]]
    _programs_bound: str | None

    # -- rules ----------------------------------------------------------------------------

    @property
    def strict(self) -> bool:
        """True in strict mode."""
        return self.mode is Mode.STRICT

    def _violate(self, rule: Rule, call: str, detail: str) -> None:
        """Strict: raise ProfileViolation. Emulate: record the warning and return."""
        if self.strict:
            raise ProfileViolation(rule, call, self.profile.name, detail)
        self._builder.warn(rule, call, detail)

    def warn(self, rule: Rule | str, call: str, detail: str) -> None:
        """Record a warning in the trace (the rules use it; callers may add their own).

        Parameters
        ----------
        rule : Rule or str
            A GL or shader rule of :class:`~andar_py.profiles.rules.Rule` (or its name).
        call, detail : str
            The call that broke it, and what the device did instead.
        """
        self._builder.warn(rule_of(rule), str(call), str(detail))

    # -- ownership ------------------------------------------------------------------------

    def _live(self, call: str) -> None:
        """RenderError when this context was released (its GL objects no longer exist)."""
        if self._released:
            raise RenderError(
                f"{call}: this DeviceContext ({self.profile.name!r}, {self.mode.value}) was "
                "released; create a new DeviceContext (or Renderer) to draw again"
            )

    def _label(self, label: str) -> str:
        """``label`` made unique (``#2``, ``#3``... appended) so traces stay unambiguous."""
        if not isinstance(label, str) or not label or label == SCREEN or ":" in label:
            raise ConfigError(
                "label must be a non-empty string other than 'screen' and without ':', "
                f"got {brief(label)}",
                key="label",
                value=label,
            )
        base, n = label, 2
        while label in self._labels:
            label = f"{base}#{n}"
            n += 1
        self._labels.add(label)
        return label

    def _own(self, gl_object: Any) -> Any:
        """Keep ``gl_object`` for :meth:`release`; returns it."""
        self._owned.append(gl_object)
        return gl_object

    # -- viewport and binding -------------------------------------------------------------

    def _clamp_viewport(
        self, vp: tuple[int, int, int, int], call: str
    ) -> tuple[int, int, int, int]:
        """``vp`` clamped to MAX_VIEWPORT_DIMS, reporting ``viewport_size`` when it had to be."""
        limit = self.profile.limits["MAX_VIEWPORT_DIMS"]
        x, y, w, h = vp
        if w > limit or h > limit:
            self._violate(
                Rule.VIEWPORT_SIZE,
                call,
                f"viewport {w}x{h} exceeds MAX_VIEWPORT_DIMS {limit}; the device clamps it",
            )
            w, h = min(w, limit), min(h, limit)
        return (x, y, w, h)

    def _use(self, fb: Framebuffer) -> None:
        """Bind ``fb`` in GL with the whole-target viewport (clamped as the device would)."""
        fb.gl.use()
        limit = self.profile.limits["MAX_VIEWPORT_DIMS"]
        fb.gl.viewport = (0, 0, min(fb.size[0], limit), min(fb.size[1], limit))

    def _record_bind(self, fb: Framebuffer) -> None:
        """Record a framebuffer bind with the bytes per pixel a tiler stores and reloads."""
        self._builder.bind_framebuffer(
            fb.target,
            fb.size,
            color_bytes_per_pixel=fb.color_bytes_per_pixel,
            depth_bytes_per_pixel=fb.depth_bytes_per_pixel,
        )
