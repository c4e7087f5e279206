"""Device profiles: what a 2010-era GLES 2.0 GPU could do, as data.

One YAML file per device lives beside this module, in ``andar_py/profiles/``. Every number in it
is a mapping ``{value: ..., source: ...}`` where ``source`` is a tag from the research notes
(``"[S2]"``), ``"paper"``, ``"inferred ..."``, ``"unverified"`` or ``"calibrated"``; a calibrated
number also names the figure it was fitted to
(``fitted_to: "paper: reflection 12 FPS on the Harmony"``). A file may start from another profile
with ``base: <name>`` and override whole sections or single keys (lists are replaced, mappings
merged).

Schema (every section required unless it comes from ``base``)::

    name, display_name, gpu_name : str
    renderer            : {value: tile_based | immediate, source}
    limits              : the eleven GL_MAX_* values below, keys without the ``GL_`` prefix
    extensions          : [{name: GL_..., source}]
    precision           : fragment_highp, vertex_highp (bool), fragment_mediump_bits (int)
    depth               : bits (int), renderbuffer_bits ([int]), stencil_bits (int)
    formats             : color_renderable, color_sampleable, color_filterable,
                          depth_renderable, depth_sampleable ([format name]),
                          float_stored_as_half (bool)
    npot                : repeat, mipmap (bool)  -- what NPOT textures may use
    gpu                 : clock_mhz, pipes, fill_rate_mpix_s, texel_rate_mtex_s,
                          triangle_rate_mtri_s, bandwidth_gb_s  (all > 0)
    cpu                 : cores, mhz (> 0), neon (bool)
    display             : width, height, refresh_hz (> 0)
    driver              : debug_build (bool), debug_factor (> 0), draw_overhead_us,
                          call_overhead_us, frame_overhead_us, tile_flush_us,
                          readback_stall_us (>= 0), upload_mb_s (> 0)
    tracking            : cycles_per_pixel (>= 0), neon_speedup (> 0)
    sources             : {tag: citation}   (optional)

Any problem in a file raises :class:`~andar_py.errors.ProfileError` naming the file and the key
path (``gpu.clock_mhz``) and quoting the offending value.
"""

from __future__ import annotations

import enum
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .._io import brief, is_file, load_yaml
from ..errors import ProfileError

__all__ = [
    "COLOR_FORMATS",
    "DEPTH_FORMATS",
    "LIMIT_KEYS",
    "PROFILE_DIR",
    "CalibratedParameter",
    "CpuSpec",
    "DeviceProfile",
    "Display",
    "DriverFactors",
    "Formats",
    "GpuRates",
    "NpotRules",
    "RendererKind",
    "TrackingCost",
    "load_profile",
    "profile_names",
]

PROFILE_DIR = Path(__file__).resolve().parent

#: The GL_MAX_* limits every profile states, without the ``GL_`` prefix.
LIMIT_KEYS: tuple[str, ...] = (
    "MAX_TEXTURE_SIZE",
    "MAX_CUBE_MAP_TEXTURE_SIZE",
    "MAX_RENDERBUFFER_SIZE",
    "MAX_VIEWPORT_DIMS",
    "MAX_VERTEX_ATTRIBS",
    "MAX_VERTEX_UNIFORM_VECTORS",
    "MAX_FRAGMENT_UNIFORM_VECTORS",
    "MAX_VARYING_VECTORS",
    "MAX_VERTEX_TEXTURE_IMAGE_UNITS",
    "MAX_TEXTURE_IMAGE_UNITS",
    "MAX_COMBINED_TEXTURE_IMAGE_UNITS",
)

#: Colour format names used by profiles and :class:`~andar_py.device.DeviceContext`.
#: ``*8`` are unsigned-normalised 8-bit channels, ``*16f`` half float, ``*32f`` float.
COLOR_FORMATS: frozenset[str] = frozenset(
    {"alpha8", "rgb565", "rgba4", "rgb5_a1"}
    | {
        f"{base}{bits}"
        for base in ("luminance", "luminance_alpha", "rgb", "rgba")
        for bits in ("8", "16f", "32f")
    }
)
#: Depth format names (bits of the depth component).
DEPTH_FORMATS: frozenset[str] = frozenset({"depth16", "depth24", "depth32"})


class RendererKind(enum.Enum):
    """How the GPU rasterises: binning into on-chip tiles, or straight to memory."""

    TILE_BASED = "tile_based"
    IMMEDIATE = "immediate"


@dataclass(frozen=True)
class CalibratedParameter:
    """A profile number fitted to a published figure.

    Attributes
    ----------
    key : str
        Key path in the profile file, e.g. ``"driver.debug_factor"``.
    value : float
        The fitted value.
    fitted_to : str
        The figure it was fitted to, e.g. ``"paper: reflection 12 FPS on the Harmony"``.
    """

    key: str
    value: float
    fitted_to: str


@dataclass(frozen=True)
class Formats:
    """Texture and renderbuffer formats by use (names from :data:`COLOR_FORMATS`)."""

    color_renderable: frozenset[str]
    color_sampleable: frozenset[str]
    color_filterable: frozenset[str]
    depth_renderable: frozenset[str]
    depth_sampleable: frozenset[str]
    float_stored_as_half: bool


@dataclass(frozen=True)
class NpotRules:
    """What a non-power-of-two texture may use.

    Core ES 2.0 (§3.8.2): an NPOT texture is complete only with CLAMP_TO_EDGE wrapping and a
    NEAREST or LINEAR minification filter; otherwise it samples (0, 0, 0, 1).

    Attributes
    ----------
    repeat : bool
        REPEAT / MIRRORED_REPEAT wrapping allowed on NPOT (GL_OES_texture_npot).
    mipmap : bool
        Mipmaps (glGenerateMipmap and mipmap filters) allowed on NPOT
        (GL_OES_texture_npot, GL_IMG_texture_npot, GL_NV_texture_npot_2D_mipmap).
    """

    repeat: bool
    mipmap: bool


@dataclass(frozen=True)
class GpuRates:
    """GPU throughput. Units in the names: MHz, pixels/s, texels/s, triangles/s, GB/s."""

    clock_mhz: float
    pipes: int
    fill_rate_mpix_s: float
    texel_rate_mtex_s: float
    triangle_rate_mtri_s: float
    bandwidth_gb_s: float


@dataclass(frozen=True)
class CpuSpec:
    """Application CPU: core count, clock in MHz, NEON SIMD present."""

    cores: int
    mhz: float
    neon: bool


@dataclass(frozen=True)
class Display:
    """The device's screen: size in pixels and refresh (the vsync cap) in Hz."""

    width: int
    height: int
    refresh_hz: float

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in pixels."""
        return (self.width, self.height)


@dataclass(frozen=True)
class DriverFactors:
    """CPU-side driver costs (microseconds, MB/s) and the debug-build multiplier.

    ``debug_factor`` multiplies every CPU-side driver cost (per draw, per call, per frame,
    upload copies): the Harmony's debug build ran checked, logging GL/EGL libraries.
    """

    debug_build: bool
    debug_factor: float
    draw_overhead_us: float
    call_overhead_us: float
    frame_overhead_us: float
    upload_mb_s: float
    tile_flush_us: float
    readback_stall_us: float


@dataclass(frozen=True)
class TrackingCost:
    """CPU cost of marker tracking per camera pixel (cycles) and the speed-up NEON gives."""

    cycles_per_pixel: float
    neon_speedup: float


@dataclass(frozen=True)
class DeviceProfile:
    """One device's capabilities, rates and quirks (load with :func:`load_profile`).

    Attributes
    ----------
    name, display_name, gpu_name : str
    renderer : RendererKind
    limits : Mapping[str, int]
        The :data:`LIMIT_KEYS` values (``MAX_VIEWPORT_DIMS`` is the square limit).
    extensions : frozenset[str]
        Full extension names, e.g. ``"GL_OES_depth_texture"``.
    fragment_highp, vertex_highp : bool
        Whether ``highp float`` exists in that stage (``GL_FRAGMENT_PRECISION_HIGH``).
    fragment_mediump_bits : int
        Float width of fragment mediump (16 on SGX, 20 on Tegra 2's FP20 ALU).
    depth_bits : int
        Depth bits of the window surface (the "screen").
    depth_renderbuffer_bits : frozenset[int]
        Depth renderbuffer sizes the device can allocate.
    stencil_bits : int
    formats : Formats
    npot : NpotRules
    gpu : GpuRates
    cpu : CpuSpec
    display : Display
    driver : DriverFactors
    tracking : TrackingCost
    sources : Mapping[str, str]
        Key path → source tag for every number (``"gpu.clock_mhz" → "[S27]"``).
    citations : Mapping[str, str]
        Source tag → citation text (the file's ``sources:`` section).
    calibrated : Mapping[str, CalibratedParameter]
        The fitted parameters, by key path.
    path : Path or None
        The file it was loaded from.
    """

    name: str
    display_name: str
    gpu_name: str
    renderer: RendererKind
    limits: Mapping[str, int]
    extensions: frozenset[str]
    fragment_highp: bool
    vertex_highp: bool
    fragment_mediump_bits: int
    depth_bits: int
    depth_renderbuffer_bits: frozenset[int]
    stencil_bits: int
    formats: Formats
    npot: NpotRules
    gpu: GpuRates
    cpu: CpuSpec
    display: Display
    driver: DriverFactors
    tracking: TrackingCost
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)
    citations: Mapping[str, str] = field(default_factory=dict, compare=False)
    calibrated: Mapping[str, CalibratedParameter] = field(default_factory=dict, compare=False)
    path: Path | None = field(default=None, compare=False)

    def __hash__(self) -> int:
        return hash((self.name, self.display_name, self.extensions))

    @property
    def tiler(self) -> bool:
        """True for a tile-based renderer (framebuffer switches cost a tile store + reload)."""
        return self.renderer is RendererKind.TILE_BASED

    @property
    def depth_texture(self) -> bool:
        """True when depth textures can be created and sampled (GL_OES_depth_texture)."""
        return self.has_extension("GL_OES_depth_texture") and bool(self.formats.depth_sampleable)

    def has_extension(self, name: str) -> bool:
        """Whether the profile exposes extension ``name`` (``GL_`` prefix optional)."""
        full = name if name.startswith("GL_") else f"GL_{name}"
        return full in self.extensions

    def limit(self, key: str) -> int:
        """The value of limit ``key`` (with or without the ``GL_`` prefix)."""
        k = key[3:] if key.startswith("GL_") else key
        try:
            return self.limits[k]
        except KeyError:
            raise ProfileError(
                f"profile {self.name!r} has no limit {key!r}; known: {sorted(self.limits)}"
            ) from None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary (what ``andar devices NAME --json`` prints)."""
        return {
            "name": self.name,
            "display_name": self.display_name,
            "gpu_name": self.gpu_name,
            "renderer": self.renderer.value,
            "limits": dict(self.limits),
            "extensions": sorted(self.extensions),
            "fragment_highp": self.fragment_highp,
            "vertex_highp": self.vertex_highp,
            "fragment_mediump_bits": self.fragment_mediump_bits,
            "depth_bits": self.depth_bits,
            "depth_renderbuffer_bits": sorted(self.depth_renderbuffer_bits),
            "stencil_bits": self.stencil_bits,
            "depth_texture": self.depth_texture,
            "formats": {
                "color_renderable": sorted(self.formats.color_renderable),
                "color_sampleable": sorted(self.formats.color_sampleable),
                "color_filterable": sorted(self.formats.color_filterable),
                "depth_renderable": sorted(self.formats.depth_renderable),
                "depth_sampleable": sorted(self.formats.depth_sampleable),
                "float_stored_as_half": self.formats.float_stored_as_half,
            },
            "npot": {"repeat": self.npot.repeat, "mipmap": self.npot.mipmap},
            "gpu": vars(self.gpu).copy(),
            "cpu": vars(self.cpu).copy(),
            "display": vars(self.display).copy(),
            "driver": vars(self.driver).copy(),
            "tracking": vars(self.tracking).copy(),
            "calibrated": {
                k: {"value": c.value, "fitted_to": c.fitted_to} for k, c in self.calibrated.items()
            },
            "sources": dict(self.sources),
            "path": str(self.path) if self.path else None,
        }


# ---------------------------------------------------------------------------------------------
# loading


def profile_names() -> list[str]:
    """Names of the bundled profiles (``desktop``, ``droid``, ``es2-minimum``, ...), sorted."""
    return sorted(p.stem for p in PROFILE_DIR.glob("*.yaml"))


_CACHE: dict[tuple[str, float], DeviceProfile] = {}


def load_profile(name_or_path: str | os.PathLike[str] | DeviceProfile) -> DeviceProfile:
    """Load a device profile by bundled name or from a YAML file.

    Parameters
    ----------
    name_or_path : str, os.PathLike or DeviceProfile
        A bundled name (see :func:`profile_names`), a path to a ``.yaml`` file, or a profile
        (returned unchanged).

    Returns
    -------
    DeviceProfile
        Loaded profiles are cached by file and modification time.

    Raises
    ------
    ProfileError
        Unknown name, unreadable file, or a malformed file (names the file and key path).
    """
    if isinstance(name_or_path, DeviceProfile):
        return name_or_path
    if isinstance(name_or_path, os.PathLike) and isinstance(os.fspath(name_or_path), str):
        name_or_path = Path(name_or_path)
    if not isinstance(name_or_path, (str, Path)):
        raise ProfileError(
            f"device profile must be a name, a path or a DeviceProfile, got {brief(name_or_path)}"
        )
    text = str(name_or_path)
    bundled = PROFILE_DIR / f"{text}.yaml"
    if isinstance(name_or_path, str) and "/" not in text and is_file(bundled):
        path = bundled
    else:
        path = Path(name_or_path)
        if not is_file(path):
            raise ProfileError(
                f"unknown device profile {text!r}: not a bundled name "
                f"({', '.join(profile_names())})"
                " and not a file"
            )
    path = path.resolve()
    key = (str(path), path.stat().st_mtime)
    cached = _CACHE.get(key)
    if cached is None:
        cached = _parse(_read_merged(path, ()), path)
        _CACHE[key] = cached
    return cached


def _read_yaml(path: Path) -> dict[str, Any]:
    data = load_yaml(path, what="device profile", error=ProfileError)
    if not isinstance(data, dict):
        raise ProfileError(
            f"{path}: a device profile must be a mapping, got {type(data).__name__}", path=path
        )
    return data


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict) and "value" not in v:
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def _read_merged(path: Path, chain: tuple[Path, ...]) -> dict[str, Any]:
    if path in chain:
        raise ProfileError(
            f"{path}: key 'base': profiles inherit in a cycle {[str(p) for p in chain]}",
            path=path,
            key="base",
        )
    data = _read_yaml(path)
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str):
        raise ProfileError(
            f"{path}: key 'base': expected a profile name, got {brief(base)}", path=path, key="base"
        )
    base_path = PROFILE_DIR / f"{base}.yaml"
    if not is_file(base_path):
        base_path = (path.parent / base).resolve()
        if not is_file(base_path):
            raise ProfileError(
                f"{path}: key 'base': unknown profile {brief(base)}", path=path, key="base"
            )
    return _merge(_read_merged(base_path, (*chain, path)), data)


class _Reader:
    """Pulls typed, sourced values out of a profile mapping, naming file + key on error."""

    def __init__(self, data: dict[str, Any], path: Path) -> None:
        self.data = data
        self.path = path
        self.sources: dict[str, str] = {}
        self.calibrated: dict[str, CalibratedParameter] = {}

    def fail(self, key: str, what: str) -> ProfileError:
        return ProfileError(f"{self.path}: key {key!r}: {what}", path=self.path, key=key)

    def raw(self, key: str) -> Any:
        node: Any = self.data
        for part in key.split("."):
            if not isinstance(node, dict):
                raise self.fail(key, f"expected a mapping above it, got {brief(node)}")
            if part not in node:
                raise self.fail(key, "missing")
            node = node[part]
        return node

    def section(self, key: str) -> dict[str, Any]:
        node = self.raw(key)
        if not isinstance(node, dict):
            raise self.fail(key, f"expected a mapping, got {brief(node)}")
        return node

    def text(self, key: str) -> str:
        v = self.raw(key)
        if not isinstance(v, str) or not v:
            raise self.fail(key, f"expected a non-empty string, got {brief(v)}")
        return v

    def sourced(self, key: str) -> Any:
        node = self.raw(key)
        if not isinstance(node, dict) or "value" not in node:
            raise self.fail(key, f"expected {{value: ..., source: ...}}, got {brief(node)}")
        src = node.get("source")
        if not isinstance(src, str) or not src:
            raise self.fail(f"{key}.source", f"every number needs a source, got {brief(src)}")
        self.sources[key] = src
        fitted = node.get("fitted_to")
        if src == "calibrated" and not (isinstance(fitted, str) and fitted):
            raise self.fail(f"{key}.fitted_to", "a calibrated value must name the figure it fits")
        if fitted is not None:
            v = node["value"]
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise self.fail(key, f"a calibrated value must be a number, got {brief(v)}")
            self.calibrated[key] = CalibratedParameter(key, float(v), str(fitted))
        return node["value"]

    def boolean(self, key: str) -> bool:
        v = self.sourced(key)
        if not isinstance(v, bool):
            raise self.fail(key, f"expected true or false, got {brief(v)}")
        return v

    def number(self, key: str, *, minimum: float = 0.0, strict: bool = True) -> float:
        v = self.sourced(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(key, f"expected a number, got {brief(v)}")
        if v != v or v in (float("inf"), float("-inf")):
            raise self.fail(key, f"expected a finite number, got {brief(v)}")
        if (strict and v <= minimum) or (not strict and v < minimum):
            op = ">" if strict else ">="
            raise self.fail(key, f"must be {op} {minimum:g}, got {brief(v)}")
        return float(v)

    def integer(self, key: str, *, minimum: int = 0) -> int:
        v = self.sourced(key)
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(key, f"expected an integer, got {brief(v)}")
        if v < minimum:
            raise self.fail(key, f"must be >= {minimum}, got {brief(v)}")
        return v

    def names(self, key: str, allowed: frozenset[str]) -> frozenset[str]:
        v = self.sourced(key)
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise self.fail(key, f"expected a list of format names, got {brief(v)}")
        bad = sorted(set(v) - allowed)
        if bad:
            raise self.fail(key, f"unknown format names {brief(bad)}; known: {sorted(allowed)}")
        return frozenset(v)


def _extensions(r: _Reader) -> set[str]:
    """The ``extensions`` list as names, each with its source recorded in ``r.sources``."""
    ext_node = r.raw("extensions")
    if not isinstance(ext_node, list):
        raise r.fail("extensions", f"expected a list of {{name, source}}, got {brief(ext_node)}")
    extensions: set[str] = set()
    for i, item in enumerate(ext_node):
        key = f"extensions[{i}]"
        if not isinstance(item, dict) or not isinstance(item.get("name"), str):
            raise r.fail(key, f"expected {{name: GL_..., source: ...}}, got {brief(item)}")
        ename = item["name"]
        if not ename.startswith("GL_"):
            raise r.fail(f"{key}.name", f"extension names start with 'GL_', got {brief(ename)}")
        src = item.get("source")
        if not isinstance(src, str) or not src:
            raise r.fail(f"{key}.source", f"every extension needs a source, got {brief(src)}")
        r.sources[f"extensions.{ename}"] = src
        extensions.add(ename)
    return extensions


def _parse(data: dict[str, Any], path: Path) -> DeviceProfile:
    r = _Reader(data, path)
    name = r.text("name")
    renderer_raw = r.sourced("renderer")
    try:
        renderer = RendererKind(renderer_raw)
    except ValueError:
        raise r.fail(
            "renderer",
            f"expected one of {[m.value for m in RendererKind]}, got {brief(renderer_raw)}",
        ) from None

    limits_node = r.section("limits")
    unknown = sorted(set(limits_node) - set(LIMIT_KEYS), key=str)
    if unknown:
        raise r.fail("limits", f"unknown limit keys {brief(unknown)}; known: {list(LIMIT_KEYS)}")
    limits = {k: r.integer(f"limits.{k}") for k in LIMIT_KEYS}

    extensions = _extensions(r)

    rb_bits = r.sourced("depth.renderbuffer_bits")
    if not isinstance(rb_bits, list) or not all(
        isinstance(b, int) and not isinstance(b, bool) and b in (16, 24, 32) for b in rb_bits
    ):
        raise r.fail(
            "depth.renderbuffer_bits", f"expected a list of 16/24/32, got {brief(rb_bits)}"
        )
    depth_bits = r.integer("depth.bits", minimum=16)
    if depth_bits not in rb_bits:
        raise r.fail(
            "depth.bits", f"{brief(depth_bits)} is not in depth.renderbuffer_bits {brief(rb_bits)}"
        )

    formats = Formats(
        color_renderable=r.names("formats.color_renderable", COLOR_FORMATS),
        color_sampleable=r.names("formats.color_sampleable", COLOR_FORMATS),
        color_filterable=r.names("formats.color_filterable", COLOR_FORMATS),
        depth_renderable=r.names("formats.depth_renderable", DEPTH_FORMATS),
        depth_sampleable=r.names("formats.depth_sampleable", DEPTH_FORMATS),
        float_stored_as_half=r.boolean("formats.float_stored_as_half"),
    )
    if formats.depth_sampleable and "GL_OES_depth_texture" not in extensions:
        raise r.fail(
            "formats.depth_sampleable",
            f"{sorted(formats.depth_sampleable)!r} needs GL_OES_depth_texture in extensions",
        )

    gpu = GpuRates(
        clock_mhz=r.number("gpu.clock_mhz"),
        pipes=r.integer("gpu.pipes", minimum=1),
        fill_rate_mpix_s=r.number("gpu.fill_rate_mpix_s"),
        texel_rate_mtex_s=r.number("gpu.texel_rate_mtex_s"),
        triangle_rate_mtri_s=r.number("gpu.triangle_rate_mtri_s"),
        bandwidth_gb_s=r.number("gpu.bandwidth_gb_s"),
    )
    cpu = CpuSpec(
        cores=r.integer("cpu.cores", minimum=1),
        mhz=r.number("cpu.mhz"),
        neon=r.boolean("cpu.neon"),
    )
    display = Display(
        width=r.integer("display.width", minimum=1),
        height=r.integer("display.height", minimum=1),
        refresh_hz=r.number("display.refresh_hz"),
    )
    driver = DriverFactors(
        debug_build=r.boolean("driver.debug_build"),
        debug_factor=r.number("driver.debug_factor"),
        draw_overhead_us=r.number("driver.draw_overhead_us", strict=False),
        call_overhead_us=r.number("driver.call_overhead_us", strict=False),
        frame_overhead_us=r.number("driver.frame_overhead_us", strict=False),
        upload_mb_s=r.number("driver.upload_mb_s"),
        tile_flush_us=r.number("driver.tile_flush_us", strict=False),
        readback_stall_us=r.number("driver.readback_stall_us", strict=False),
    )
    tracking = TrackingCost(
        cycles_per_pixel=r.number("tracking.cycles_per_pixel", strict=False),
        neon_speedup=r.number("tracking.neon_speedup"),
    )
    cites = data.get("sources") or {}
    if not isinstance(cites, dict):
        raise r.fail("sources", f"expected a mapping of tag to citation, got {brief(cites)}")
    return DeviceProfile(
        name=name,
        display_name=r.text("display_name"),
        gpu_name=r.text("gpu_name"),
        renderer=renderer,
        limits=MappingProxyType(limits),
        extensions=frozenset(extensions),
        fragment_highp=r.boolean("precision.fragment_highp"),
        vertex_highp=r.boolean("precision.vertex_highp"),
        fragment_mediump_bits=r.integer("precision.fragment_mediump_bits", minimum=10),
        depth_bits=depth_bits,
        depth_renderbuffer_bits=frozenset(rb_bits),
        stencil_bits=r.integer("depth.stencil_bits"),
        formats=formats,
        npot=NpotRules(repeat=r.boolean("npot.repeat"), mipmap=r.boolean("npot.mipmap")),
        gpu=gpu,
        cpu=cpu,
        display=display,
        driver=driver,
        tracking=tracking,
        sources=MappingProxyType(dict(r.sources)),
        citations=MappingProxyType({str(k): str(v) for k, v in cites.items()}),
        calibrated=MappingProxyType(dict(r.calibrated)),
        path=path,
    )
