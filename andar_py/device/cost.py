"""The frame-cost model: a :class:`~andar_py.device.FrameTrace` × a profile → milliseconds.

Pure arithmetic over the trace's events and the profile's rates; no GL. Every term is in
milliseconds and named in :attr:`FrameCost.breakdown`:

GPU (per draw, the slowest of its four limits, attributed to that limit)
    ``gpu_alu``    fragments × cycles per fragment / (pipes × clock)
    ``gpu_texel``  fragments × texture lookups per fragment / texel rate
    ``gpu_fill``   fragments / fill rate
    ``gpu_vertex`` primitives / triangle rate
``clear``
    A partial (scissored) clear costs its pixels at the fill rate. A whole clear is free on a
    tiler (it only sets the tile's initial state) and :data:`IMR_CLEAR_FACTOR` of the fill cost
    on an immediate-mode GPU (fast colour / Z clear).
``resolve`` (tiler)
    Leaving a framebuffer object that was drawn stores its colour tiles to memory
    (bytes / bandwidth) -- the price of rendering to a texture at all.
``tile_switch`` (tiler)
    Leaving the *screen* after drawing to it stores its colour and depth tiles, and drawing
    to it again reloads them: 2 × w × h × (colour + depth bytes) / bandwidth per switch. This
    is the paper's "binding an FBO after drawing to the screen is very slow" ([S38]); drawing
    every FBO pass before the screen makes it zero.
``flush``
    ``driver.tile_flush_us`` for every switch away from a target that was drawn (a tiler's
    tile-accelerator kick, an immediate-mode GPU's pipeline flush and cache write-back).
``upload``
    Texture bytes / ``driver.upload_mb_s`` (the driver's CPU copy), × ``debug_factor``.
``readback``
    Bytes / bandwidth + ``driver.readback_stall_us`` (glReadPixels drains the pipeline).
``driver_draw``, ``driver_calls``
    Per-draw and per-call CPU overhead, × ``debug_factor`` (the Harmony's debug build).
``frame``
    ``driver.frame_overhead_us`` × ``debug_factor`` (eglSwapBuffers), plus on a tiler the
    final store of the screen's colour tiles.
``tracking_shared_core``
    AndAR tracks in its own thread. With one CPU core (the Droid) that thread and the render
    thread cannot overlap, so each rendered frame also pays one tracking pass; with two or more
    cores this term is 0 and tracking only sets the separate tracking rate.

``screen_store`` (tiler)
    The final store of the screen's colour tiles before the swap.
``cpu_gpu_overlap``
    The driver queues GPU work and returns, so one frame's CPU side (uploads, driver calls,
    tracking on a shared core) overlaps the GPU side: the frame takes ``max(cpu, gpu)``. This
    term is ``-min(cpu, gpu)`` so that the breakdown sums to ``ms``; a readback drains the
    pipeline and serialises the two (the term is then 0).

``fps`` is ``min(refresh, 1000 / ms)`` -- the vsync cap.
Tracking: ``camera pixels × tracking.cycles_per_pixel / (cpu MHz × NEON speed-up)``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from .._io import brief
from ..errors import ConfigError, ProfileError
from ..profiles import DeviceProfile, load_profile
from .trace import (
    SCREEN,
    Clear,
    Create,
    Draw,
    FramebufferBind,
    FrameTrace,
    ProgramBind,
    Readback,
    TextureBind,
    Upload,
)

__all__ = [
    "BREAKDOWN_KEYS",
    "CAMERA_FPS",
    "DEFAULT_CAMERA_SIZE",
    "IMR_CLEAR_FACTOR",
    "PAPER_FPS",
    "PAPER_TOLERANCE",
    "CalibrationReport",
    "CalibrationRow",
    "FrameCost",
    "calibration_report",
    "estimate",
    "fit_parameter",
    "tracking_cost",
    "without_display_readback",
]

#: Camera preview rate, the ceiling of the tracking rate (Hz).
CAMERA_FPS = 30.0  # Hz
#: Camera frame tracked when the trace does not say (``meta["camera_size"]``), pixels.
DEFAULT_CAMERA_SIZE = (640, 480)  # px, AndAR's camera_para.dat size
#: A whole-target clear on an immediate-mode GPU costs this fraction of a fill (fast clear).
IMR_CLEAR_FACTOR = 0.25  # unverified
#: The paper's reflection frame rates (the calibration targets), FPS.
PAPER_FPS: Mapping[str, float] = MappingProxyType({"droid": 3.0, "harmony": 12.0, "xoom": 60.0})
#: Relative tolerance the model must meet on the paper's figures.
PAPER_TOLERANCE = 0.15
#: Largest value any term may reach (keeps absurd traces finite), ms.
_MAX_MS = 1e300

BREAKDOWN_KEYS: tuple[str, ...] = (
    "gpu_alu",
    "gpu_texel",
    "gpu_fill",
    "gpu_vertex",
    "clear",
    "resolve",
    "tile_switch",
    "flush",
    "upload",
    "readback",
    "driver_draw",
    "driver_calls",
    "frame",
    "screen_store",
    "tracking_shared_core",
    "cpu_gpu_overlap",
)
_GPU_KEYS = frozenset(
    {
        "gpu_alu",
        "gpu_texel",
        "gpu_fill",
        "gpu_vertex",
        "clear",
        "resolve",
        "tile_switch",
        "flush",
        "screen_store",
    }
)


@dataclass(frozen=True)
class FrameCost:
    """The modelled cost of one frame on one device.

    Attributes
    ----------
    device : str
    ms : float
        Time per frame before the vsync cap (the sum of ``breakdown``), ms.
    fps : float
        Render rate, ``min(refresh, 1000 / ms)``.
    frame_ms : float
        ``1000 / fps`` (what a frame takes on screen, vsync included), ms.
    vsync_capped : bool
    breakdown : Mapping[str, float]
        ms per term (:data:`BREAKDOWN_KEYS`).
    gpu_ms, cpu_ms : float
        The GPU and CPU work (``ms = max(cpu_ms, gpu_ms)`` unless a readback serialises them).
    tracking_ms : float
        One tracking pass over the camera frame, ms.
    tracking_fps : float
        Tracking rate (camera rate at most; shared with rendering on one core).
    counts : Mapping[str, int]
        draws, fragments, framebuffer switches, switches after drawing to the screen, bytes.
    """

    device: str
    ms: float
    fps: float
    frame_ms: float
    vsync_capped: bool
    breakdown: Mapping[str, float]
    gpu_ms: float
    cpu_ms: float
    tracking_ms: float
    tracking_fps: float
    counts: Mapping[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (ms rounded to µs)."""
        return {
            "device": self.device,
            "ms": round(self.ms, 3),
            "fps": round(self.fps, 3),
            "frame_ms": round(self.frame_ms, 3),
            "vsync_capped": self.vsync_capped,
            "gpu_ms": round(self.gpu_ms, 3),
            "cpu_ms": round(self.cpu_ms, 3),
            "tracking_ms": round(self.tracking_ms, 3),
            "tracking_fps": round(self.tracking_fps, 3),
            "breakdown": {k: round(v, 3) for k, v in self.breakdown.items()},
            "counts": dict(self.counts),
        }


def _f(x: Any) -> float:
    """A count or rate as a finite float (huge ints saturate instead of overflowing)."""
    try:
        v = float(x)
    except OverflowError:
        return _MAX_MS
    if not math.isfinite(v):
        return _MAX_MS
    return min(max(v, 0.0), _MAX_MS)


def _rate(profile: DeviceProfile, key: str, *, zero_ok: bool = False) -> float:
    """Read ``key`` (``"gpu.clock_mhz"``) from the profile, re-checking it (profiles built with
    ``dataclasses.replace`` bypass the loader's checks)."""
    section, name = key.split(".")
    v = getattr(getattr(profile, section), name)
    bad = isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
    if bad or v < 0 or (v == 0 and not zero_ok):
        where = f" ({profile.path})" if profile.path else ""
        op = ">= 0" if zero_ok else "> 0"
        raise ProfileError(f"profile {profile.name!r}{where}: key {key!r} must be {op}, got {v!r}")
    return float(v)


def tracking_cost(
    profile: DeviceProfile | str, camera_size: tuple[int, int] = DEFAULT_CAMERA_SIZE
) -> float:
    """CPU time of one tracking pass over a ``camera_size`` frame on ``profile``, ms.

    ``w × h × tracking.cycles_per_pixel / (cpu.mhz × 1e6 × s)`` with ``s`` the NEON speed-up
    when the CPU has NEON, else 1.
    """
    p = load_profile(profile)
    cpp = _rate(p, "tracking.cycles_per_pixel", zero_ok=True)
    mhz = _rate(p, "cpu.mhz")
    speed = _rate(p, "tracking.neon_speedup") if p.cpu.neon else 1.0
    w, h = camera_size
    return min(_f(w) * _f(h) * cpp / (mhz * 1e6 * speed) * 1e3, _MAX_MS)


@dataclass(frozen=True)
class _Rates:
    """The profile numbers the model divides or multiplies by, in SI units (re-checked)."""

    clock_hz: float
    pipes: float
    fill: float  # pixels / s
    texel: float  # texels / s
    tri: float  # triangles / s
    bw: float  # bytes / s
    upload_bps: float  # bytes / s
    dbg: float  # debug-driver factor
    draw_us: float  # per-event CPU / GPU overheads, µs
    call_us: float
    frame_us: float
    flush_us: float
    stall_us: float
    refresh: float  # Hz
    cores: float
    tiler: bool

    @classmethod
    def of(cls, p: DeviceProfile) -> _Rates:
        def us(key: str) -> float:
            return _rate(p, key, zero_ok=True)

        return cls(
            clock_hz=_rate(p, "gpu.clock_mhz") * 1e6,
            pipes=_rate(p, "gpu.pipes"),
            fill=_rate(p, "gpu.fill_rate_mpix_s") * 1e6,
            texel=_rate(p, "gpu.texel_rate_mtex_s") * 1e6,
            tri=_rate(p, "gpu.triangle_rate_mtri_s") * 1e6,
            bw=_rate(p, "gpu.bandwidth_gb_s") * 1e9,
            upload_bps=_rate(p, "driver.upload_mb_s") * 1e6,
            dbg=_rate(p, "driver.debug_factor"),
            draw_us=us("driver.draw_overhead_us"),
            call_us=us("driver.call_overhead_us"),
            frame_us=us("driver.frame_overhead_us"),
            flush_us=us("driver.tile_flush_us"),
            stall_us=us("driver.readback_stall_us"),
            refresh=_rate(p, "display.refresh_hz"),
            cores=_rate(p, "cpu.cores"),
            tiler=p.tiler,
        )


def _pixels(size: tuple[int, int]) -> float:
    return _f(size[0]) * _f(size[1])


class _Walk:
    """One pass over a trace's events, accumulating the breakdown (ms) and the counts.

    Framebuffer state: the bound target, which targets were drawn since bound, and on a tiler
    the screen stored mid-frame, reloaded by the first non-clearing touch after it is bound
    again (see ``tile_switch`` in the module docstring).
    """

    def __init__(self, rates: _Rates) -> None:
        self.r = rates
        self.b = dict.fromkeys(BREAKDOWN_KEYS, 0.0)
        self.draws = self.calls = self.switches = self.after_screen = self.readbacks = 0
        self.fragments = self.up_bytes = self.rb_bytes = 0.0
        self.current: FramebufferBind | None = None
        self.drawn: dict[str, bool] = {}
        self.stored: dict[str, FramebufferBind] = {}
        self.pending_reload: FramebufferBind | None = None
        self.screen_bind: FramebufferBind | None = None

    def _first_touch(self, whole_clear: bool) -> None:
        fb, self.pending_reload = self.pending_reload, None
        if fb is not None and not whole_clear:  # a full clear takes the fast path: no reload
            bpp = fb.color_bytes_per_pixel + fb.depth_bytes_per_pixel
            self.b["tile_switch"] += _pixels(fb.size) * bpp / self.r.bw * 1e3

    def bind(self, ev: FramebufferBind) -> None:
        self.calls += 1
        cur, r = self.current, self.r
        if cur is not None and ev.target == cur.target:
            return
        if cur is not None and self.drawn.get(cur.target):
            self.switches += 1
            self.b["flush"] += r.flush_us / 1e3
            px = _pixels(cur.size)
            if cur.target == SCREEN:
                self.after_screen += 1
                if r.tiler:
                    bpp = cur.color_bytes_per_pixel + cur.depth_bytes_per_pixel
                    self.b["tile_switch"] += px * bpp / r.bw * 1e3
                    self.stored[SCREEN] = cur
            elif r.tiler:
                self.b["resolve"] += px * cur.color_bytes_per_pixel / r.bw * 1e3
            self.drawn[cur.target] = False
        self.current = ev
        if ev.target == SCREEN:
            self.screen_bind = ev
        self.pending_reload = self.stored.pop(ev.target, None) if r.tiler else None

    def clear(self, ev: Clear) -> None:
        self.calls += 1
        self._first_touch(ev.whole and ev.color and ev.depth)
        px = _f(ev.pixels)
        if not ev.whole:
            self.b["clear"] += px / self.r.fill * 1e3
        elif not self.r.tiler:
            self.b["clear"] += IMR_CLEAR_FACTOR * px / self.r.fill * 1e3
        self.drawn[ev.target] = True

    def draw(self, ev: Draw) -> None:
        self.draws += 1
        self._first_touch(False)
        r, frags = self.r, _f(ev.fragments)
        self.fragments += frags
        terms = {
            "gpu_alu": frags * _f(ev.cycles_per_fragment) / (r.pipes * r.clock_hz) * 1e3,
            "gpu_texel": frags * _f(ev.texture_lookups_per_fragment) / r.texel * 1e3,
            "gpu_fill": frags / r.fill * 1e3,
            "gpu_vertex": _f(ev.primitives) / r.tri * 1e3,
        }
        key = max(terms, key=lambda k: terms[k])  # the draw's limit takes its whole time
        self.b[key] += terms[key]
        self.drawn[ev.target] = True

    def upload(self, ev: Upload) -> None:
        self.calls += 1
        self.up_bytes += _f(ev.bytes)
        self.b["upload"] += _f(ev.bytes) / self.r.upload_bps * 1e3 * self.r.dbg

    def readback(self, ev: Readback) -> None:
        self.calls += 1
        self.readbacks += 1
        self.rb_bytes += _f(ev.bytes)
        self.b["readback"] += _f(ev.bytes) / self.r.bw * 1e3 + self.r.stall_us / 1e3

    def call(self, ev: Any) -> None:
        self.calls += 1

    def per_frame(self, meta: Mapping[str, Any]) -> None:
        """The terms paid once per frame or per call count, after the last event."""
        r, b = self.r, self.b
        b["driver_draw"] = self.draws * r.draw_us / 1e3 * r.dbg
        b["driver_calls"] = self.calls * r.call_us / 1e3 * r.dbg
        b["frame"] = r.frame_us / 1e3 * r.dbg
        if r.tiler:
            sb = self.screen_bind or FramebufferBind(SCREEN, _meta_size(meta, "size", (0, 0)))
            b["screen_store"] = _pixels(sb.size) * sb.color_bytes_per_pixel / r.bw * 1e3

    def counts(self) -> dict[str, int]:
        return {
            "draws": self.draws,
            "fragments": int(min(self.fragments, 2**62)),
            "framebuffer_switches": self.switches,
            "switches_after_screen": self.after_screen,
            "upload_bytes": int(min(self.up_bytes, 2**62)),
            "readback_bytes": int(min(self.rb_bytes, 2**62)),
        }


#: What each event kind adds (TraceWarning: nothing; it records an emulated rule).
_ON_EVENT: Mapping[type, Any] = MappingProxyType(
    {
        FramebufferBind: _Walk.bind,
        Clear: _Walk.clear,
        Draw: _Walk.draw,
        Upload: _Walk.upload,
        Readback: _Walk.readback,
        ProgramBind: _Walk.call,
        TextureBind: _Walk.call,
        Create: _Walk.call,
    }
)


def _meta_size(meta: Mapping[str, Any], key: str, default: tuple[int, int]) -> tuple[int, int]:
    """``meta[key]`` as (width, height) pixels, ``default`` when the trace does not say.

    A trace loaded from a file may hold anything there: a value that is not two counts is a
    ConfigError naming the key, never a traceback or a silently different size.
    """
    value = meta.get(key)
    if value is None:
        return default
    try:
        if isinstance(value, (str, bytes)):
            raise ValueError(value)
        w, h = (int(v) for v in value)
    except (TypeError, ValueError, OverflowError):
        w = h = -1
    if w < 0 or h < 0:
        raise ConfigError(
            f"estimate: the trace's meta {key!r} must be (width, height) in pixels, got "
            f"{brief(value)}",
            key=f"trace.meta.{key}",
            value=value,
        )
    return (w, h)


def estimate(trace: FrameTrace, profile: DeviceProfile | str) -> FrameCost:
    """Model the cost of ``trace`` on ``profile`` (see the module docstring for every term).

    Parameters
    ----------
    trace : FrameTrace
        Recorded by a DeviceContext (or built with :class:`~andar_py.device.TraceBuilder` in
        tests). Draws carry the cycles per fragment of the profile they were recorded under.
    profile : DeviceProfile or str

    Returns
    -------
    FrameCost
        Always finite: empty traces cost the per-frame overhead, absurd counts saturate.

    Raises
    ------
    ConfigError
        ``trace`` is not a FrameTrace, or its meta ``size`` / ``camera_size`` is not
        (width, height) (names the key).
    ProfileError
        A rate the model divides by is missing, zero or negative (names the key).
    """
    if not isinstance(trace, FrameTrace):
        raise ConfigError(
            f"estimate: trace must be a FrameTrace (Frame.trace, FrameTrace.load), got "
            f"{type(trace).__name__} {brief(trace)}",
            key="trace",
            value=trace,
        )
    p = load_profile(profile)
    rates = _Rates.of(p)
    walk = _Walk(rates)
    for ev in trace.events:
        on_event = _ON_EVENT.get(type(ev))
        if on_event is not None:
            on_event(walk, ev)
    walk.per_frame(trace.meta)
    track_ms = tracking_cost(p, _meta_size(trace.meta, "camera_size", DEFAULT_CAMERA_SIZE))
    shared_core = rates.cores < 2  # AndAR's tracking thread and the render thread share it
    if shared_core:
        walk.b["tracking_shared_core"] = track_ms

    b = {k: min(v, _MAX_MS) for k, v in walk.b.items()}
    gpu = min(math.fsum(v for k, v in b.items() if k in _GPU_KEYS), _MAX_MS)
    cpu = min(math.fsum(v for k, v in b.items() if k not in _GPU_KEYS), _MAX_MS)
    b["cpu_gpu_overlap"] = 0.0 if walk.readbacks else -min(cpu, gpu)
    ms = min(max(cpu + gpu + b["cpu_gpu_overlap"], 0.0), _MAX_MS)
    fps = rates.refresh if ms <= 0 else min(rates.refresh, 1e3 / ms)
    fps = max(fps, 1e3 / _MAX_MS)
    if shared_core:
        tracking_fps = min(CAMERA_FPS, fps)
    else:
        tracking_fps = CAMERA_FPS if track_ms <= 0 else min(CAMERA_FPS, 1e3 / track_ms)
    return FrameCost(
        device=p.name,
        ms=ms,
        fps=fps,
        frame_ms=1e3 / fps,
        vsync_capped=fps >= rates.refresh,
        breakdown=MappingProxyType(b),
        gpu_ms=gpu,
        cpu_ms=cpu,
        tracking_ms=track_ms,
        tracking_fps=max(tracking_fps, 1e3 / _MAX_MS),
        counts=MappingProxyType(walk.counts()),
    )


# ---------------------------------------------------------------------------------------------
# calibration against the paper


@dataclass(frozen=True)
class CalibrationRow:
    """One device's modelled reflection rate beside the paper's.

    ``residual`` is ``fps_model / fps_paper - 1`` (0.05 = 5 % faster than the paper).
    """

    device: str
    fps_model: float
    fps_paper: float
    ms: float
    residual: float
    within: bool
    calibrated: tuple[str, ...] = ()


@dataclass(frozen=True)
class CalibrationReport:
    """The model against the paper's 3 / 12 / 60 FPS, with the tolerance it must meet."""

    rows: tuple[CalibrationRow, ...]
    tolerance: float = PAPER_TOLERANCE

    @property
    def ok(self) -> bool:
        """Every device within the tolerance."""
        return all(r.within for r in self.rows)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "tolerance": self.tolerance,
            "ok": self.ok,
            "rows": [dataclasses.asdict(r) for r in self.rows],
        }

    def to_text(self) -> str:
        """A small table: device, model FPS, paper FPS, residual, fitted parameters."""
        lines = [f"{'device':<8} {'model':>8} {'paper':>6} {'residual':>9}  fitted parameters"]
        for r in self.rows:
            lines.append(
                f"{r.device:<8} {r.fps_model:8.2f} {r.fps_paper:6.1f} {r.residual:+9.1%}  "
                f"{', '.join(r.calibrated) or '-'}"
                + ("" if r.within else f"  OUTSIDE ±{self.tolerance:.0%}")
            )
        return "\n".join(lines)


def without_display_readback(trace: FrameTrace) -> FrameTrace:
    """``trace`` without screen readbacks that come after its last draw.

    A headless renderer reads the finished screen to get its picture; the device app showed it
    instead (eglSwapBuffers), so that read is not part of the paper's workload.
    """
    events = list(trace.events)
    last_draw = max((i for i, e in enumerate(events) if isinstance(e, Draw)), default=-1)
    kept = tuple(
        e
        for i, e in enumerate(events)
        if not (isinstance(e, Readback) and e.source == SCREEN and i > last_draw)
    )
    return FrameTrace(kept, trace.meta)


def calibration_report(
    trace_by_device: Mapping[str, FrameTrace],
    *,
    tolerance: float = PAPER_TOLERANCE,
    drop_display_readback: bool = True,
) -> CalibrationReport:
    """Compare the model on each device's reflection trace with the paper's figure.

    Parameters
    ----------
    trace_by_device : mapping device name → FrameTrace
        The paper's reflection workload recorded from a render at each device's screen size,
        for any of ``droid``, ``harmony``, ``xoom``.
    tolerance : float
        Allowed relative error of the FPS.
    drop_display_readback : bool
        Ignore a final screen readback (see :func:`without_display_readback`).

    Returns
    -------
    CalibrationReport
        ``report.ok`` when every device is within ``tolerance`` of :data:`PAPER_FPS`.
    """
    rows = []
    for device, trace in trace_by_device.items():
        if drop_display_readback:
            trace = without_display_readback(trace)
        if device not in PAPER_FPS:
            raise ProfileError(f"no paper figure for device {device!r}; known: {sorted(PAPER_FPS)}")
        p = load_profile(device)
        cost = estimate(trace, p)
        paper = PAPER_FPS[device]
        residual = cost.fps / paper - 1.0
        rows.append(
            CalibrationRow(
                device,
                cost.fps,
                paper,
                cost.ms,
                residual,
                abs(residual) <= tolerance,
                tuple(
                    f"{k}={c.value:g}"
                    for k, c in p.calibrated.items()
                    if "paper" in c.fitted_to and device in c.fitted_to.lower()
                ),
            )
        )
    return CalibrationReport(tuple(rows), tolerance)


def fit_parameter(
    trace: FrameTrace,
    profile: DeviceProfile | str,
    key: str,
    target_fps: float,
    *,
    lo: float,
    hi: float,
    iterations: int = 200,
) -> float:
    """The value of profile number ``key`` that makes ``estimate(trace)`` hit ``target_fps``.

    Bisection on ``[lo, hi]`` (the modelled FPS must be monotone in the parameter), used to
    (re)derive the calibrated numbers in the profile files.

    Parameters
    ----------
    key : str
        ``"section.field"``, e.g. ``"driver.debug_factor"`` or ``"tracking.cycles_per_pixel"``.
    """
    p = load_profile(profile)
    section, name = key.split(".")

    def fps_at(x: float) -> float:
        sec = dataclasses.replace(getattr(p, section), **{name: x})
        return estimate(trace, dataclasses.replace(p, **{section: sec})).fps

    f_lo, f_hi = fps_at(lo) - target_fps, fps_at(hi) - target_fps
    if f_lo * f_hi > 0:
        raise ProfileError(
            f"cannot fit {key!r} of {p.name!r} to {target_fps} FPS in [{lo}, {hi}] "
            f"(model gives {f_lo + target_fps:.3g} .. {f_hi + target_fps:.3g} FPS)"
        )
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = fps_at(mid) - target_fps
        if f_mid == 0 or hi - lo < 1e-9 * max(1.0, abs(mid)):
            return mid
        if (f_mid > 0) == (f_lo > 0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
