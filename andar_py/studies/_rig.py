"""The shared test rig of the GPU studies: one frame, one pose, one analytic sphere.

The frame is the bundled demo frame (:func:`andar_py.bench.synth.default_frame`: Hiro on a
textured table, 640x480) and the pose its ground truth, so no tracking error enters the render
studies. The object is a sphere of ``SPHERE_RADIUS_MM`` standing ``SPHERE_HEIGHT_MM`` above the
marker. The renderer draws it as a tessellated mesh; the CPU references use the analytic
sphere ``|p - c| = r`` at the same place. Eye rays and the fold frame come from the GL
projection the renderer is given (so GL's and the references' pixels agree to the half pixel).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..bench.scenes import bench_frame
from ..bench.workloads import Workbench
from ._core import ModelledMs, Setting, StudyConfig
from ._shader_model import Arith, BackMaps, back_maps, refract_model
from .ref_optics import normalize
from .ref_precision import Precision

__all__ = [
    "Rig",
    "env_dirs",
    "eye_dirs",
    "image_error",
    "modelled_ms",
    "release",
    "render_frame",
    "rig",
    "sphere_scene",
    "workbench",
]

SPHERE_RADIUS_MM = 30.0  # mm
SPHERE_HEIGHT_MM = 30.0  # mm, centre above the marker plane
SPHERE_SEGMENTS = 96  # longitude steps of the rendered mesh (fine, so normals ~ analytic)
SPHERE_RINGS = 48  # latitude steps
MASK_ERODE_PX = 2  # px trimmed off the silhouette before comparing (edge aliasing)
REFERENCE_DEVICE = "desktop"  # profile of the renders whose images are compared


@dataclass(frozen=True)
class Rig:
    """Frame, camera and pose shared by the render studies.

    Attributes
    ----------
    image : (H, W, 3) uint8
        BGR camera frame.
    camera : CameraParams
    rotation : (3, 3) float64
        Marker → camera.
    translation : (3,) float64
        mm.
    modelview, projection : (4, 4) float64
        GL matrices (row-major).
    centre : (3,) float64
        Sphere centre, GL eye space, mm.
    tracking : TrackingResult
        The ground-truth pose of ``hiro`` in the frame, with ``camera``.
    """

    image: np.ndarray
    camera: Any
    rotation: np.ndarray
    translation: np.ndarray
    modelview: np.ndarray
    projection: np.ndarray
    centre: np.ndarray
    tracking: Any

    @property
    def size(self) -> tuple[int, int]:
        return (int(self.image.shape[1]), int(self.image.shape[0]))

    @property
    def radius(self) -> float:
        return SPHERE_RADIUS_MM


@functools.lru_cache(maxsize=1)
def rig() -> Rig:
    """The default rig (cached): the bench frame and its ground truth
    (:func:`andar_py.bench.scenes.bench_frame`, the frame ``andar bench devices`` prices)."""
    image, tracking = bench_frame()
    (pose,) = tracking.markers
    cam = tracking.camera
    mv = pose.modelview
    centre = (mv @ np.array([0.0, 0.0, SPHERE_HEIGHT_MM, 1.0]))[:3]
    return Rig(
        np.array(image),
        cam,
        pose.rotation,
        pose.translation,
        mv,
        cam.gl_projection(),
        centre,
        tracking,
    )


def defaults() -> Any:
    """The library's default render options (:class:`andar_py.scene.RenderOptions`), read live
    so the studies' notion of "the default" follows the library."""
    from ..scene import RenderOptions

    return RenderOptions()


def thickness_n(mode: str, n_fragments: int) -> np.ndarray | None:
    """Wyman's d_N per fragment, (N,) float64 mm, for thickness ``mode`` ``"blend"``, else None.

    For the sphere d_N (the distance through the object along -N) is the diameter everywhere.
    """
    if mode != "blend":
        return None
    return np.full(n_fragments, 2.0 * SPHERE_RADIUS_MM)


def default_thickness_n(n_fragments: int) -> np.ndarray | None:
    """:func:`thickness_n` for the library's default thickness mode."""
    return thickness_n(defaults().thickness.value, n_fragments)


#: Whether a device profile's fragment shaders can run at each emulated precision.
PRECISION_OFFERED: Mapping[Precision, Callable[[Any], bool]] = {
    Precision.HIGHP: lambda p: bool(p.fragment_highp),
    Precision.MEDIUMP: lambda p: p.fragment_mediump_bits == 16,
    Precision.TEGRA2: lambda p: p.fragment_mediump_bits == 20,
}


def face_px(cfg: StudyConfig) -> int:
    """Cube-face size of the render studies: the library's default (128 under ``--quick``)."""
    return 128 if cfg.quick else int(defaults().cube_face)


def shader_precision(source: str, shader: str = "reflection.frag") -> Any:
    """The fragment precision ``shader`` runs at on ``source`` ("here" or a device name).

    highp when the shader asks for it behind ``GL_FRAGMENT_PRECISION_HIGH`` and the profile has
    fragment highp; otherwise the profile's mediump (16 bits: fp16, 20 bits: the Tegra 2's FP20).
    "here" is the reference renders' profile (:data:`REFERENCE_DEVICE`).
    """
    from glsl_es import SHADER_DIR

    from ..device import load_profile
    from .ref_precision import Precision

    prof = load_profile(REFERENCE_DEVICE if source == "here" else source)
    text = (SHADER_DIR / shader).read_text(encoding="utf-8")
    asks_highp = "GL_FRAGMENT_PRECISION_HIGH" in text and "precision highp float" in text
    if prof.fragment_highp and (asks_highp or "precision mediump float" not in text):
        return Precision.HIGHP
    return {16: Precision.MEDIUMP, 20: Precision.TEGRA2}.get(
        prof.fragment_mediump_bits, Precision.HIGHP
    )


def eye_dirs(r: Rig) -> np.ndarray:
    """Unit GL eye-space rays through every pixel centre, (H, W, 3) float64.

    Inverts the projection's x, y and w rows: the direction d with ``P (d, 0)`` landing on
    pixel ``(u, v)`` under GL's viewport (``u = (ndc_x + 1) W / 2 - 0.5``, v down).
    """
    w, h = r.size
    xs, ys = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    ndc = np.stack([(xs + 0.5) / w * 2 - 1, 1 - (ys + 0.5) / h * 2, np.ones_like(xs)], -1)
    a = r.projection[[0, 1, 3], :3]
    return normalize(ndc @ np.linalg.inv(a).T)


def env_dirs(r: Rig, inner: tuple[float, float, float, float], d: np.ndarray) -> np.ndarray:
    """Fold-frame directions of eye directions ``d`` (..., 3), from the fold's definition.

    The fold frame puts pixel ``(u, v)`` of the back-face rectangle S (centre ``cx, cy``,
    half-size ``hw, hh``) at ``((u - cx) / hw, -(v - cy) / hh, -1)``. With the clip
    coordinates ``(c_x, c_y, w) = P (d, 0)`` that is, multiplied through by ``w``,
    ``(((c_x / w + 1) W / 2 - 0.5 - cx) w / hw, ...)`` -- linear in d, so directions toward the
    viewer (w < 0) continue onto the front face.
    """
    w_img, h_img = r.size
    cx, cy, hw, hh = inner
    clip = d @ r.projection[[0, 1, 3], :3].T
    cxc, cyc, ww = clip[..., 0], clip[..., 1], clip[..., 2]
    u_w = (cxc + ww) * (w_img / 2.0) - 0.5 * ww
    v_w = (ww - cyc) * (h_img / 2.0) - 0.5 * ww
    return np.stack([(u_w - cx * ww) / hw, -(v_w - cy * ww) / hh, -ww], axis=-1)


def reflect_frame(r: Rig, inner: tuple[float, float, float, float]) -> np.ndarray:
    """The reflection pass's eye → cube rotation, from its definition: (3, 3) float64.

    The rotation takes the eye ray through the centre of S to -Z and keeps eye +Y up, so every
    face spans 90 degrees as in an ordinary environment map (a proper rotation, not the fold
    map :func:`env_dirs` used for refraction, which is what makes eta = 1 see through).
    """
    w, h = r.size
    cx, cy = inner[0], inner[1]
    ndc = np.array([(cx + 0.5) / w * 2 - 1, 1 - (cy + 0.5) / h * 2, 1.0])
    fwd = np.linalg.solve(r.projection[[0, 1, 3], :3], ndc)
    back = -fwd / np.linalg.norm(fwd)
    right = np.cross([0.0, 1.0, 0.0], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    return np.stack([right, up, back])


def sphere_mask(r: Rig, dirs: np.ndarray, erode: int = MASK_ERODE_PX) -> np.ndarray:
    """Pixels whose eye ray hits the analytic sphere, eroded by ``erode`` px: (H, W) bool."""
    import cv2

    from .ref_optics import sphere_entry

    _, hit = sphere_entry(np.zeros(3), dirs, r.centre, r.radius)
    if erode > 0:
        k = np.ones((2 * erode + 1, 2 * erode + 1), np.uint8)
        hit = cv2.erode(hit.astype(np.uint8), k).astype(bool)
    return hit


def sphere_scene(material: Mapping[str, Any], render: Mapping[str, Any]) -> Any:
    """The one-sphere scene on marker ``hiro`` with ``material`` and ``render`` options."""
    from ..scene import Scene

    return Scene.from_dict(
        {
            "render": dict(render),
            "objects": [
                {
                    "name": "ball",
                    "marker": "hiro",
                    "mesh": {
                        "primitive": "sphere",
                        "radius": SPHERE_RADIUS_MM,
                        "segments": SPHERE_SEGMENTS,
                        "rings": SPHERE_RINGS,
                    },
                    "transform": {"translate": [0.0, 0.0, SPHERE_HEIGHT_MM]},
                    "material": dict(material),
                }
            ],
        },
        source="<study scene>",
    )


_bench: Workbench | None = None


def workbench() -> Workbench:
    """The renderers of the studies (made on first use, released by :func:`release`)."""
    global _bench
    if _bench is None:
        _bench = Workbench()
    return _bench


def release() -> None:
    """Release the studies' renderers and their GL contexts."""
    global _bench
    bench, _bench = _bench, None
    if bench is not None:
        bench.close()


def renderer(device: str) -> Any:
    """The Renderer for ``device`` in emulate mode at the rig's size."""
    return workbench().renderer(device, rig().size)


def render_frame(scene: Any, *, device: str = REFERENCE_DEVICE, keep: bool = False) -> Any:
    """Render the rig's frame with ``scene`` on ``device``; ``keep`` reads intermediates back."""
    r = rig()
    rend = renderer(device)
    kwargs: dict[str, Any] = {"camera": r.camera}
    if keep:
        kwargs["keep_intermediates"] = True
    return rend.render(scene, r.image, r.tracking, **kwargs)


def with_render_times(
    cfg: StudyConfig, settings: list[Setting], scenes: list[Any]
) -> list[Setting]:
    """``settings`` with ``ms`` set to the median render time here of the matching scene, all
    scenes timed round-robin in one renderer (:meth:`StudyConfig.time_many`)."""
    times = cfg.time_many([functools.partial(render_frame, sc) for sc in scenes])
    return [dataclasses.replace(s, ms=t) for s, t in zip(settings, times, strict=True)]


def render_ms(cfg: StudyConfig, scene: Any, *, device: str = REFERENCE_DEVICE) -> float:
    """Median wall time here of rendering the rig's frame with ``scene`` (finish included)."""
    return cfg.time(lambda: render_frame(scene, device=device))


def modelled_ms(
    cfg: StudyConfig, scene: Any, available: Callable[[Any], bool] | None = None
) -> ModelledMs:
    """Frame ms the cost model gives on each of ``cfg.devices`` for ``scene``; None where
    ``available(profile)`` is False.

    Each device's frame is the one ``andar bench devices`` prices
    (:meth:`andar_py.bench.workloads.Workbench.record`): the rig's frame and pose rendered under
    the device's profile at its screen size, the steady-state (second) frame's trace costed.
    The GPU part of each frame is kept in the result's ``gpu``.
    """
    from ..device import estimate, load_profile

    r = rig()
    out: dict[str, float | None] = {}
    gpu: dict[str, float | None] = {}
    for dev in cfg.devices:
        prof = load_profile(dev)
        if available is not None and not available(prof):
            out[dev] = gpu[dev] = None
            continue
        trace = workbench().record(scene, prof, frame=r.image, tracking=r.tracking, camera=r.camera)
        cost = estimate(trace, prof)
        out[dev] = float(cost.ms) if math.isfinite(cost.ms) else None
        gpu[dev] = float(cost.gpu_ms) if math.isfinite(cost.gpu_ms) else None
    return ModelledMs(out, gpu)


def image_error(a: np.ndarray, b: np.ndarray, mask: np.ndarray) -> float:
    """Mean absolute difference over ``mask`` and the colour channels, 8-bit levels."""
    da = np.asarray(a, dtype=np.float64)[mask]
    db = np.asarray(b, dtype=np.float64)[mask]
    return float(np.mean(np.abs(da - db))) if da.size else float("nan")


@functools.lru_cache(maxsize=1)
def analytic() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eye rays, the eroded sphere mask and the exact entry normals: (H, W, 3), (H, W),
    (H, W, 3) float64 / bool."""
    from .ref_optics import sphere_entry

    r = rig()
    d = eye_dirs(r)
    t, hit = sphere_entry(np.zeros(3), d, r.centre, r.radius)
    p1 = d * np.where(hit, t, 0.0)[..., None]
    n = normalize(p1 - r.centre)
    return d, sphere_mask(r, d), n


def fold_regions_of(frame: Any, scene: Any) -> Any:
    """The exact fold's regions (S, M) for the SSBB the renderer used in ``frame``."""
    from ..render.fold import fold_layout
    from .ref_fold import FoldRegions

    box = frame.stats["ssbb"]["hiro"]
    opts = scene.options
    layout = fold_layout(tuple(box), rig().size, scale=opts.ssbb_scale)
    return FoldRegions.from_layout(layout)


def reference_reflection(regions: Any) -> np.ndarray:
    """CPU reflection image: the analytic sphere's exact reflection ray, turned into the cube
    frame by :func:`reflect_frame` and looked up in the exact fold at infinite resolution.
    (H, W, 3) float64 BGR, zeros off the mask."""
    from .ref_fold import fold_lookup
    from .ref_optics import reflect

    r = rig()
    d, mask, n = analytic()
    out = np.zeros((*mask.shape, 3))
    refl = reflect(d[mask], n[mask])
    out[mask] = fold_lookup(r.image, regions, refl @ reflect_frame(r, regions.inner).T)
    return out


def reference_refraction(regions: Any, eta: float) -> tuple[np.ndarray, Any]:
    """CPU refraction image through the analytic sphere (exact two-interface trace) and the
    trace itself."""
    from .ref_fold import fold_lookup
    from .ref_optics import trace_sphere

    r = rig()
    d, mask, _ = analytic()
    tr = trace_sphere(d, r.centre, r.radius, eta)
    out = np.zeros((*mask.shape, 3))
    out[mask] = fold_lookup(r.image, regions, env_dirs(r, regions.inner, tr.direction[mask]))
    return out, tr


@functools.lru_cache(maxsize=1)
def back() -> BackMaps:
    """Ray-cast back-face maps of the analytic sphere for the rig's eye rays (cached)."""
    r = rig()
    dirs, _, _ = analytic()
    return back_maps(dirs, r.centre, r.radius)


def model_refraction(
    arith: Arith,
    eta: float,
    *,
    thickness_n: np.ndarray | None,
    decode_distance: Callable[[np.ndarray], np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`._shader_model.refract_model` on the rig's exact fragments and back maps.

    ``decode_distance`` defaults to the identity (the back distance stored exactly).
    Returns the exit directions (N, 3) float64 and the exit-TIR flags (N,) bool.
    """
    r = rig()
    fr = fragments()
    return refract_model(
        arith,
        fr.position,
        fr.normal,
        fr.pixels,
        back(),
        decode_distance if decode_distance is not None else (lambda x: x),
        r.projection,
        r.size,
        eta,
        thickness_n=thickness_n,
    )


def angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between direction arrays (..., 3), degrees; NaN where either is zero."""
    na = normalize(a)
    nb = normalize(b)
    c = np.clip(np.sum(na * nb, axis=-1), -1.0, 1.0)
    zero = (np.linalg.norm(a, axis=-1) == 0) | (np.linalg.norm(b, axis=-1) == 0)
    return np.where(zero, np.nan, np.degrees(np.arccos(c)))


@dataclass(frozen=True)
class Fragments:
    """The sphere's fragments (pixels of the eroded mask), exact: pixels (N, 2) int64 (x, y),
    eye-space positions and unit normals (N, 3), the eye rays (N, 3)."""

    pixels: np.ndarray
    position: np.ndarray
    normal: np.ndarray
    ray: np.ndarray


@functools.lru_cache(maxsize=1)
def fragments() -> Fragments:
    """The analytic sphere's fragments on the rig (cached)."""
    from .ref_optics import sphere_entry

    r = rig()
    d, mask, n = analytic()
    ys, xs = np.nonzero(mask)
    ray = d[ys, xs]
    t, _ = sphere_entry(np.zeros(3), ray, r.centre, r.radius)
    return Fragments(np.stack([xs, ys], -1), ray * t[:, None], n[ys, xs], ray)
