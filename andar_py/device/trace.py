"""FrameTrace: the ordered record of one frame's GL events.

A :class:`~andar_py.device.DeviceContext` appends an event for every framebuffer bind, clear,
draw, texture upload, readback, program / texture bind, resource creation and profile warning.
The cost model (:mod:`andar_py.device.cost`) reads nothing else, so a trace built by hand with
:class:`TraceBuilder` is costed exactly like a recorded one (the calibration and the pure tests
use that).

Targets are named by string: ``"screen"`` is the window surface (an offscreen RGBA8 framebuffer
in this headless port); any other name is the label of a framebuffer object, with
``"<label>:<face>"`` for a cube-map face attached to it (faces ``+x -x +y -y +z -z``).

JSON form (``FrameTrace.to_json()``)::

    {"meta": {...}, "events": [{"kind": "draw", "program": "reflection", ...}, ...]}
"""

from __future__ import annotations

import enum
import json
import math
import numbers
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from types import MappingProxyType
from typing import Any, ClassVar

from .. import limits
from .._io import as_path, brief, load_json, parse_json, write_text_atomic
from ..errors import FormatError

__all__ = [
    "SCREEN",
    "Clear",
    "Create",
    "Draw",
    "Event",
    "EventKind",
    "FrameTrace",
    "FramebufferBind",
    "ProgramBind",
    "Readback",
    "TextureBind",
    "TraceBuilder",
    "TraceWarning",
    "Upload",
]

#: Name of the window surface ("the screen") in traces.
SCREEN = "screen"


class EventKind(str, enum.Enum):
    """The closed set of trace event kinds (the ``"kind"`` key in JSON)."""

    BIND_FRAMEBUFFER = "bind_framebuffer"
    CLEAR = "clear"
    DRAW = "draw"
    UPLOAD = "upload"
    READBACK = "readback"
    BIND_PROGRAM = "bind_program"
    BIND_TEXTURE = "bind_texture"
    CREATE = "create"
    WARNING = "warning"


@dataclass(frozen=True)
class Event:
    """Base of every trace event."""

    kind: ClassVar[EventKind]

    def to_json(self) -> dict[str, Any]:
        """The event as a JSON-ready dict with its ``"kind"``."""
        d: dict[str, Any] = {"kind": self.kind.value}
        for k, v in asdict(self).items():
            d[k] = list(v) if isinstance(v, tuple) else v
        return d


@dataclass(frozen=True)
class FramebufferBind(Event):
    """``glBindFramebuffer``: drawing now goes to ``target`` of ``size`` (w, h) pixels.

    ``color_bytes_per_pixel`` and ``depth_bytes_per_pixel`` describe the target's attachments
    (what a tiler stores and reloads when it switches away and back).
    """

    kind: ClassVar[EventKind] = EventKind.BIND_FRAMEBUFFER
    target: str
    size: tuple[int, int]
    color_bytes_per_pixel: int = 4
    depth_bytes_per_pixel: int = 0


@dataclass(frozen=True)
class Clear(Event):
    """``glClear`` of ``target``: which buffers, and the pixels covered (whole or scissored)."""

    kind: ClassVar[EventKind] = EventKind.CLEAR
    target: str
    color: bool
    depth: bool
    pixels: int
    whole: bool


@dataclass(frozen=True)
class Draw(Event):
    """``glDrawArrays`` / ``glDrawElements``.

    Attributes
    ----------
    program : str
        Program label.
    target : str
        The bound framebuffer when it was issued.
    mode : str
        ``"triangles"``, ``"triangle_strip"``, ...
    vertices, primitives : int
    fragments : int
        Fragments that passed the depth test, measured with a samples-passed query
        (``measured=True``) or computed exactly by the caller.
    cycles_per_fragment : float
        Shader ALU cycles per fragment on one pipe (the shader validator's static count).
    texture_lookups_per_fragment : float
    textures : tuple of str
        Texture labels bound to the program's samplers.
    depth_test : bool
    measured : bool
    """

    kind: ClassVar[EventKind] = EventKind.DRAW
    program: str
    target: str
    mode: str
    vertices: int
    primitives: int
    fragments: int
    cycles_per_fragment: float
    texture_lookups_per_fragment: float
    textures: tuple[str, ...] = ()
    depth_test: bool = False
    measured: bool = False


@dataclass(frozen=True)
class Upload(Event):
    """Data the driver copies to the GPU: ``bytes`` sent to ``texture`` as ``fmt``.

    ``resource`` says what was written: ``"texture"`` (``glTexImage2D`` /
    ``glTexSubImage2D``; ``size`` is the region, texels) or ``"buffer"`` (a vertex buffer
    rewritten with ``glBufferSubData``; ``texture`` is then ``<geometry>.<attribute>``,
    ``fmt`` the vertex format, e.g. ``"float32x2"``, and ``size`` is (vertices, 1)).
    """

    kind: ClassVar[EventKind] = EventKind.UPLOAD
    texture: str
    bytes: int
    fmt: str
    size: tuple[int, int]
    resource: str = "texture"


@dataclass(frozen=True)
class Readback(Event):
    """``glReadPixels`` of ``source`` (``bytes`` as ``fmt``, region ``size``)."""

    kind: ClassVar[EventKind] = EventKind.READBACK
    source: str
    bytes: int
    fmt: str
    size: tuple[int, int]


@dataclass(frozen=True)
class ProgramBind(Event):
    """``glUseProgram`` (only recorded when the program changes)."""

    kind: ClassVar[EventKind] = EventKind.BIND_PROGRAM
    program: str


@dataclass(frozen=True)
class TextureBind(Event):
    """``glBindTexture`` of ``texture`` on ``unit`` (only recorded when it changes)."""

    kind: ClassVar[EventKind] = EventKind.BIND_TEXTURE
    texture: str
    unit: int


@dataclass(frozen=True)
class Create(Event):
    """A GL object was created: ``resource`` is texture / cube_map / renderbuffer / ..."""

    kind: ClassVar[EventKind] = EventKind.CREATE
    resource: str
    label: str
    size: tuple[int, int] = (0, 0)
    fmt: str = ""
    bytes: int = 0


@dataclass(frozen=True)
class TraceWarning(Event):
    """A profile rule the call broke in emulate mode, and what the device did instead."""

    kind: ClassVar[EventKind] = EventKind.WARNING
    rule: str
    call: str
    detail: str


_BY_KIND: dict[str, type[Event]] = {
    cls.kind.value: cls
    for cls in (
        FramebufferBind,
        Clear,
        Draw,
        Upload,
        Readback,
        ProgramBind,
        TextureBind,
        Create,
        TraceWarning,
    )
}


def _event_from_json(d: Any, where: str) -> Event:
    if not isinstance(d, dict):
        raise FormatError(f"{where}: expected an event object, got {brief(d)}")
    kind = d.get("kind")
    cls = _BY_KIND.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise FormatError(f"{where}: unknown event kind {brief(kind)}; known: {sorted(_BY_KIND)}")
    kwargs: dict[str, Any] = {}
    for f in fields(cls):
        if f.name in d:
            kwargs[f.name] = _field_from_json(f.name, str(f.type), d[f.name], f"{where}: {kind!r}")
    try:
        return cls(**kwargs)
    except TypeError as exc:
        raise FormatError(f"{where}: bad {kind!r} event {brief(d)} ({exc})") from exc


def _field_from_json(name: str, annotation: str, v: Any, where: str) -> Any:
    """One event field read from JSON, checked against its annotation (FormatError if not)."""
    if annotation == "int":
        return _count(name, v, where)
    if annotation == "float":
        return _rate(name, v, where)
    if annotation == "str" and not isinstance(v, str):
        raise FormatError(f"{where}: field {name!r} must be a string, got {brief(v)}")
    if annotation == "bool" and not isinstance(v, bool):
        raise FormatError(f"{where}: field {name!r} must be true or false, got {brief(v)}")
    if annotation == "tuple[int, int]":
        if not isinstance(v, list) or len(v) != 2:
            raise FormatError(f"{where}: field {name!r} must be [w, h], got {brief(v)}")
        return (_count(name, v[0], where), _count(name, v[1], where))
    if annotation == "tuple[str, ...]" and not (
        isinstance(v, list) and all(isinstance(x, str) for x in v)
    ):
        raise FormatError(f"{where}: field {name!r} must be a list of strings, got {brief(v)}")
    return tuple(v) if isinstance(v, list) else v


@dataclass(frozen=True)
class FrameTrace:
    """One frame's GL events, in order.

    Attributes
    ----------
    events : tuple of Event
    meta : Mapping[str, Any]
        Free-form facts about the frame: ``device`` (profile it was recorded under), ``mode``,
        ``size`` (screen w, h), ``camera_size`` (w, h of the camera frame, for the tracking cost).
    """

    events: tuple[Event, ...] = ()
    meta: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    def __iter__(self) -> Iterator[Event]:
        return iter(self.events)

    def __len__(self) -> int:
        return len(self.events)

    def of(self, kind: type[Event]) -> list[Any]:
        """The events of one class, in order (e.g. ``trace.of(Draw)``)."""
        return [e for e in self.events if isinstance(e, kind)]

    @property
    def draws(self) -> list[Draw]:
        """The draw events."""
        return self.of(Draw)

    @property
    def warnings(self) -> list[TraceWarning]:
        """The profile warnings recorded in emulate mode."""
        return self.of(TraceWarning)

    @property
    def fragments(self) -> int:
        """Total fragments shaded by all draws."""
        return sum(d.fragments for d in self.draws)

    def counts(self) -> dict[str, int]:
        """Number of events per kind."""
        out: dict[str, int] = {}
        for e in self.events:
            out[e.kind.value] = out.get(e.kind.value, 0) + 1
        return out

    def concat(self, other: FrameTrace) -> FrameTrace:
        """This trace followed by ``other`` (meta from ``self``, then ``other``'s additions)."""
        return FrameTrace(self.events + other.events, MappingProxyType({**other.meta, **self.meta}))

    def with_meta(self, **meta: Any) -> FrameTrace:
        """A copy with ``meta`` keys added or replaced."""
        return FrameTrace(self.events, MappingProxyType({**self.meta, **meta}))

    # -- JSON ------------------------------------------------------------------------------

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict ``{"meta": {...}, "events": [...]}``."""
        meta = {k: list(v) if isinstance(v, tuple) else v for k, v in self.meta.items()}
        return {"meta": meta, "events": [e.to_json() for e in self.events]}

    def dumps(self) -> str:
        """The trace as a JSON string."""
        return json.dumps(self.to_json())

    @classmethod
    def from_json(cls, data: Any, *, source: str = "<trace>") -> FrameTrace:
        """Rebuild a trace from :meth:`to_json` output; FormatError names the bad event."""
        if not isinstance(data, dict) or not isinstance(data.get("events"), list):
            raise FormatError(
                f"{source}: expected {{'meta': ..., 'events': [...]}}, got {brief(data)}"
            )
        meta = data.get("meta") or {}
        if not isinstance(meta, dict):
            raise FormatError(f"{source}: key 'meta': expected an object, got {brief(meta)}")
        events = tuple(
            _event_from_json(e, f"{source}: events[{i}]") for i, e in enumerate(data["events"])
        )
        meta_t = {k: tuple(v) if isinstance(v, list) else v for k, v in meta.items()}
        return cls(events, MappingProxyType(meta_t))

    @classmethod
    def loads(cls, text: str, *, source: str = "<trace>") -> FrameTrace:
        """Parse a JSON string written by :meth:`dumps`."""
        return cls.from_json(parse_json(text, source, what="trace"), source=source)

    def save(self, path: str | Path) -> None:
        """Write the trace as JSON (atomically)."""
        write_text_atomic(as_path(path, what="trace file", key="path"), self.dumps())

    @classmethod
    def load(cls, path: str | Path) -> FrameTrace:
        """Read a trace written by :meth:`save`."""
        p = as_path(path, what="trace file", key="path")
        data = load_json(
            p, what="trace", limit=limits.MAX_TRACE_FILE_BYTES, limit_name="MAX_TRACE_FILE_BYTES"
        )
        return cls.from_json(data, source=str(p))


def _count(name: str, value: Any, where: str = "") -> int:
    at = f"{where}: " if where else ""
    integral = isinstance(value, numbers.Integral) and not isinstance(value, bool)
    if not integral and (
        isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value)
    ):
        raise FormatError(
            f"{at}trace event field {name!r} must be a finite count, got {brief(value)}"
        )
    if value < 0:
        raise FormatError(f"{at}trace event field {name!r} must be >= 0, got {brief(value)}")
    return int(value) if integral else int(float(value))


def _rate(name: str, value: Any, where: str = "") -> float:
    at = f"{where}: " if where else ""
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        value = min(int(value), 10**300)
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise FormatError(
            f"{at}trace event field {name!r} must be a finite number, got {brief(value)}"
        )
    if value < 0:
        raise FormatError(f"{at}trace event field {name!r} must be >= 0, got {brief(value)}")
    return float(value)


class TraceBuilder:
    """Builds a :class:`FrameTrace` event by event (by hand, or inside a DeviceContext).

    The convenience methods track the bound framebuffer so that draws and clears name their
    target without repeating it.

    Examples
    --------
    >>> b = TraceBuilder(meta={"size": (854, 480)})
    >>> b.upload("camera", 640 * 480 * 3, "rgb8", (640, 480))
    >>> b.bind_framebuffer("screen", (854, 480), depth_bytes_per_pixel=3)
    >>> b.clear(pixels=854 * 480)
    >>> b.draw("background", fragments=854 * 480, cycles_per_fragment=4, lookups=1)
    >>> len(b.build())
    4
    """

    def __init__(self, meta: Mapping[str, Any] | None = None) -> None:
        self.events: list[Event] = []
        self.meta: dict[str, Any] = dict(meta or {})
        self.target = SCREEN
        self.target_size: tuple[int, int] = tuple(self.meta.get("size", (0, 0)))  # type: ignore[assignment]
        self._program: str | None = None
        self._units: dict[int, str] = {}

    def append(self, event: Event) -> None:
        """Append any event."""
        if isinstance(event, FramebufferBind):
            self.target, self.target_size = event.target, tuple(event.size)  # type: ignore[assignment]
        self.events.append(event)

    def build(self) -> FrameTrace:
        """The trace so far (a snapshot; the builder keeps going)."""
        return FrameTrace(tuple(self.events), MappingProxyType(dict(self.meta)))

    def reset(self) -> None:
        """Drop all events (the bound framebuffer and program are kept)."""
        self.events.clear()

    # -- convenience -----------------------------------------------------------------------

    def bind_framebuffer(
        self,
        target: str,
        size: tuple[int, int],
        *,
        color_bytes_per_pixel: int = 4,
        depth_bytes_per_pixel: int = 0,
    ) -> None:
        """Record a framebuffer bind (``target`` is ``"screen"`` or an FBO label)."""
        w, h = (_count("size", s) for s in size)
        self.append(
            FramebufferBind(target, (w, h), int(color_bytes_per_pixel), int(depth_bytes_per_pixel))
        )

    def clear(self, *, color: bool = True, depth: bool = True, pixels: int | None = None) -> None:
        """Record a clear of the bound target (``pixels`` None = the whole target)."""
        whole_px = self.target_size[0] * self.target_size[1]
        px = whole_px if pixels is None else _count("pixels", pixels)
        self.append(Clear(self.target, bool(color), bool(depth), px, px >= whole_px))

    def draw(
        self,
        program: str,
        *,
        fragments: int,
        cycles_per_fragment: float,
        lookups: float = 0.0,
        vertices: int = 3,
        primitives: int | None = None,
        mode: str = "triangles",
        textures: Iterable[str] = (),
        depth_test: bool = False,
        measured: bool = False,
    ) -> None:
        """Record a draw to the bound target (binds the program first if it changed)."""
        self.bind_program(program)
        n_vert = _count("vertices", vertices)
        prims = n_vert // 3 if primitives is None else _count("primitives", primitives)
        self.append(
            Draw(
                program=program,
                target=self.target,
                mode=mode,
                vertices=n_vert,
                primitives=prims,
                fragments=_count("fragments", fragments),
                cycles_per_fragment=_rate("cycles_per_fragment", cycles_per_fragment),
                texture_lookups_per_fragment=_rate("lookups", lookups),
                textures=tuple(textures),
                depth_test=bool(depth_test),
                measured=bool(measured),
            )
        )

    def upload(
        self,
        texture: str,
        nbytes: int,
        fmt: str,
        size: tuple[int, int],
        *,
        resource: str = "texture",
    ) -> None:
        """Record an upload of ``nbytes`` bytes (a texture's texels, or a vertex ``"buffer"``)."""
        self.append(
            Upload(
                texture, _count("bytes", nbytes), fmt, (int(size[0]), int(size[1])), str(resource)
            )
        )

    def readback(self, source: str, nbytes: int, fmt: str, size: tuple[int, int]) -> None:
        """Record a ``glReadPixels`` of ``nbytes`` bytes."""
        self.append(Readback(source, _count("bytes", nbytes), fmt, (int(size[0]), int(size[1]))))

    def bind_program(self, program: str) -> None:
        """Record a program bind if ``program`` is not the current one."""
        if program != self._program:
            self._program = program
            self.append(ProgramBind(program))

    def bind_texture(self, texture: str, unit: int = 0) -> None:
        """Record a texture bind if ``unit`` does not already hold ``texture``."""
        if self._units.get(unit) != texture:
            self._units[unit] = texture
            self.append(TextureBind(texture, int(unit)))

    def create(
        self,
        resource: str,
        label: str,
        size: tuple[int, int] = (0, 0),
        fmt: str = "",
        nbytes: int = 0,
    ) -> None:
        """Record the creation of a GL object."""
        self.append(Create(resource, label, (int(size[0]), int(size[1])), fmt, int(nbytes)))

    def warn(self, rule: str, call: str, detail: str) -> None:
        """Record a profile warning (emulate mode)."""
        self.append(TraceWarning(rule, call, detail))
