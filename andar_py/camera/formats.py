"""Camera files: ARToolKit ``camera_para.dat`` (v1–v5) and OpenCV-style YAML / JSON.

``camera_para.dat`` (ARToolKit, all fields big-endian)
------------------------------------------------------
``int32 xsize, int32 ysize, float64 mat[3][4]`` (row-major ``K [I|0]``) followed by the
distortion factors. The version is told apart by the file length (``paramFile.c``):

======== ====== ======= ==========================================================================
version  bytes  factors meaning of the factors, in file order
======== ====== ======= ==========================================================================
1        136    4       ``x0, y0, f, s`` (ARToolKit 2.x): centre, radial factor ×1e-8, scale.
                        ideal→observed: ``x = (ix-x0)·s``, ``d = 1 - f/1e8·(x²+y²)``,
                        ``ox = x·d + x0``. (artoolkitX swaps f and s *in memory*; the file keeps
                        this order.)
2        144    5       ``x0, y0, s, f1, f2``: ``d = 1 - f1/1e8·l - f2/1e13·l²``, ``l = x²+y²``.
3        152    6       ``x0, y0, s, ar, f1, f2``: as v2, the observed x offset times ``ar``.
4        176    9       ``k1, k2, p1, p2, fx, fy, cx, cy, s``: OpenCV radial+tangential model on
                        ``x = (ix-cx)·s/fx``, ``y = (iy-cy)·s/fy``; ``ox = x'·fx + cx``.
5        240    17      ``k1..k2, p1, p2, k3..k6, s1..s4, fx, fy, cx, cy, s``: OpenCV rational
                        model with thin-prism terms, same ``s``/``fx``/``cx`` convention.
======== ====== ======= ==========================================================================

Only the exact lengths above are accepted (a file holding several parameter sets is rejected).
v1 and v4 can be written.

OpenCV-style YAML / JSON
------------------------
``{width, height, K: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]], dist: [k1, k2, p1, p2, k3]}``;
optionally ``artoolkit: {version, factors[, frame]}`` (written for cameras that came from a
``.dat``, so that a YAML round trip keeps the exact native model). OpenCV ``FileStorage`` files
(``%YAML:1.0``, ``camera_matrix`` / ``distortion_coefficients`` as ``!!opencv-matrix``,
``image_width`` / ``image_height``) are read too. Files are read through the package's one
YAML / JSON reader (:mod:`andar_py._io`): duplicate keys, alias bombs and deep nesting are
refused with the file and line.

For cameras with an ARToolKit model, :attr:`CameraParams.dist` is a least-squares OpenCV
approximation (for tools such as ``cv2.undistort``); andar_py's own mappings always use the exact
native model.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .. import limits
from .._io import (
    as_path,
    brief,
    parse_json,
    parse_yaml,
    read_limited,
    write_bytes_atomic,
    write_json_atomic,
    write_text_atomic,
)
from ..errors import ConfigError, FormatError
from ._checks import check_size
from .constants import DAT_SIZES, IDENTITY_FRAME
from .distortion import DistortionModel
from .params import CameraParams

__all__ = ["from_dat_bytes", "from_dict", "load", "save", "to_dat_bytes", "to_dict"]

_HEADER = struct.Struct(">ii12d")
_TEXT_SUFFIXES = (".yaml", ".yml", ".json")
# cv2.FileStorage calibration keys → this format's keys, and the ones it writes that we ignore.
_OPENCV_NAMES = {
    "image_width": "width",
    "image_height": "height",
    "camera_matrix": "K",
    "distortion_coefficients": "dist",
}
_OPENCV_IGNORED = ("calibration_time", "nframes", "flags", "avg_reprojection_error")


def load(path: str | bytes | os.PathLike[str]) -> CameraParams:
    """Load a ``camera_para.dat`` (v1–v5 by length), ``.yaml`` / ``.yml`` or ``.json`` file.

    Raises
    ------
    FormatError
        See :meth:`CameraParams.load`.
    ConfigError
        ``path`` is not a path.
    """
    p = as_path(path, what="camera file", key="path")
    data = read_limited(
        p,
        what="camera file",
        limit=limits.MAX_CONFIG_FILE_BYTES,
        limit_name="MAX_CONFIG_FILE_BYTES",
    )
    suffix = p.suffix.lower()
    if suffix in _TEXT_SUFFIXES:
        return _from_text(data, str(p), suffix)
    return from_dat_bytes(data, source=str(p))


def from_dat_bytes(data: bytes, *, source: str = "<bytes>") -> CameraParams:
    """Parse the bytes of a ``camera_para.dat`` (see the module docstring for the layout)."""
    if not isinstance(source, str):
        raise ConfigError(f"source must be a str, got {type(source).__name__}", key="source")
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise ConfigError(
            f"camera_para.dat contents must be bytes, got {type(data).__name__}", key="data"
        )
    data = bytes(data)
    n = len(data)
    versions = {size: v for v, (size, _) in DAT_SIZES.items()}
    if n not in versions:
        expected = ", ".join(f"{s} (v{v})" for v, (s, _) in DAT_SIZES.items())
        what = "truncated or empty" if n < DAT_SIZES[1][0] else "wrong length"
        raise FormatError(
            f"{source!r} is not an ARToolKit camera_para.dat: {what}, {n} bytes "
            f"(expected {expected})",
            path=source,
        )
    version = versions[n]
    xsize, ysize, *mat = _HEADER.unpack_from(data, 0)
    nf = DAT_SIZES[version][1]
    factors = struct.unpack_from(f">{nf}d", data, _HEADER.size)
    try:
        check_size(xsize, ysize, repr(source), FormatError)
    except FormatError as exc:
        raise FormatError(
            f"{exc} (big-endian int32 header of a v{version} file)", path=source, key="size"
        ) from None
    vals = np.array(mat + list(factors))
    if not np.all(np.isfinite(vals)):
        raise FormatError(
            f"{source!r}: non-finite value in camera parameters "
            f"(mat={brief(list(mat))}, dist_factor={brief(list(factors))})",
            path=source,
        )
    try:
        return CameraParams.from_artoolkit(
            xsize, ysize, np.reshape(mat, (3, 4)), version, factors, source=source
        )
    except (ConfigError, FormatError) as exc:
        raise FormatError(str(exc), path=source, key=exc.key, value=exc.value) from None


def _v1_factors(cam: CameraParams) -> tuple[float, ...]:
    """v1 factors [x0, y0, f, s] for writing: exact for a v1 model, else a fit."""
    if cam.model is DistortionModel.ARTOOLKIT_V1 and cam.frame == IDENTITY_FRAME:
        return cam.factors
    # o - c = (i - c)(a + b r²) with c = (cx, cy): a = s, b = -f s³ / 1e8 (linear in a, b).
    ideal = cam._fit_grid()
    obs = cam.ideal_to_observed(ideal)
    c = np.array([cam.cx, cam.cy])
    d = ideal - c
    r2 = np.sum(d * d, axis=1)
    A = np.concatenate([np.stack([d[:, 0], d[:, 0] * r2], 1), np.stack([d[:, 1], d[:, 1] * r2], 1)])
    b = np.concatenate([obs[:, 0] - c[0], obs[:, 1] - c[1]])
    (a, bb), *_ = np.linalg.lstsq(A, b, rcond=None)
    if not a > 0.0:
        raise ConfigError(
            f"cannot express this camera's distortion as ARToolKit v1 (s={brief(a)})",
            key="version",
        )
    return (float(c[0]), float(c[1]), float(-bb * 1e8 / a**3), float(a))


def _v4_factors(cam: CameraParams) -> tuple[float, ...]:
    """v4 factors [k1, k2, p1, p2, fx, fy, cx, cy, s] for writing."""
    if cam.model is DistortionModel.ARTOOLKIT_V4:
        return cam.factors
    if cam.K[0, 1] != 0.0:
        raise ConfigError(
            "cannot write a camera with skew (K[0][1] != 0) as ARToolKit v4", key="version"
        )
    if cam.model is DistortionModel.OPENCV and cam.dist[4] != 0.0:
        raise ConfigError(
            f"cannot write k3={brief(float(cam.dist[4]))} to ARToolKit v4 (k1, k2, p1, p2 only)",
            key="version",
        )
    k1, k2, p1, p2 = (float(v) for v in cam.dist[:4])
    return (k1, k2, p1, p2, cam.fx, cam.fy, cam.cx, cam.cy, 1.0)


def to_dat_bytes(cam: CameraParams, version: int | None = None) -> bytes:
    """``cam`` as ``camera_para.dat`` v1 or v4 bytes (see :meth:`CameraParams.to_dat_bytes`)."""
    if version is None:
        version = 1 if cam.model is DistortionModel.ARTOOLKIT_V1 else 4
    if isinstance(version, bool) or not isinstance(version, int) or version not in (1, 4):
        raise ConfigError(
            f"can write camera_para.dat version 1 or 4 only, not {brief(version)}",
            key="version",
            value=version,
        )
    if version == 1 and cam.K[0, 1] != 0.0:
        raise ConfigError(
            "cannot write a camera with skew (K[0][1] != 0) as ARToolKit v1", key="version"
        )
    factors = _v1_factors(cam) if version == 1 else _v4_factors(cam)
    mat = np.zeros((3, 4))
    mat[:, :3] = cam.K
    return _HEADER.pack(cam.width, cam.height, *mat.ravel()) + struct.pack(
        f">{len(factors)}d", *factors
    )


def to_dict(cam: CameraParams) -> dict[str, Any]:
    """The YAML/JSON form: ``{width, height, K, dist[, artoolkit]}``, plain Python types."""
    d: dict[str, Any] = {
        "width": cam.width,
        "height": cam.height,
        "K": cam.K.tolist(),
        "dist": cam.dist.tolist(),
    }
    version = cam.model.artoolkit_version
    if version is not None:
        art: dict[str, Any] = {"version": version, "factors": list(cam.factors)}
        if cam.frame != IDENTITY_FRAME:
            art["frame"] = list(cam.frame)
        d["artoolkit"] = art
    return d


def _fail(source: str, message: str, key: str | None = None, value: Any = None) -> FormatError:
    return FormatError(f"{source!r}: {message}", path=source, key=key, value=value)


def _numeric_array(v: Any, source: str, key: str) -> np.ndarray:
    """``v`` (nested lists of numbers) as float64; FormatError naming ``key`` otherwise."""
    try:
        obj = np.array(v, dtype=object)
        ok = obj.size > 0 and all(
            isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)
            for x in obj.ravel()
        )
        arr = np.array(v, dtype=np.float64) if ok else None
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is None:
        raise _fail(source, f"key {key!r} must hold numbers, got {brief(v)}", key, v)
    if not np.all(np.isfinite(arr)):
        raise _fail(source, f"key {key!r} holds non-finite values: {brief(v)}", key, v)
    return arr


def _normalise_opencv_storage(d: Mapping[Any, Any]) -> Mapping[Any, Any]:
    """Map cv2.FileStorage calibration keys onto {width, height, K, dist}."""
    if not any(k in d for k in _OPENCV_NAMES):
        return d
    out: dict[Any, Any] = {}
    for k, v in d.items():
        if k in _OPENCV_NAMES:
            out[_OPENCV_NAMES[k]] = v
        elif k not in _OPENCV_IGNORED:
            out[k] = v
    return out


def _artoolkit_model(
    art: Any, source: str
) -> tuple[DistortionModel, tuple[float, ...], tuple[float, ...]]:
    """(model, factors, frame) of the ``artoolkit:`` mapping of a camera file."""
    if not isinstance(art, Mapping) or set(art) - {"version", "factors", "frame"}:
        raise _fail(
            source,
            f"key 'artoolkit' must be a mapping of version, factors[, frame], got {brief(art)}",
            "artoolkit",
            art,
        )
    if "version" not in art or "factors" not in art:
        raise _fail(source, "key 'artoolkit' needs 'version' and 'factors'", "artoolkit")
    fac = _numeric_array(art["factors"], source, "artoolkit.factors").reshape(-1)
    frame = _numeric_array(art.get("frame", IDENTITY_FRAME), source, "artoolkit.frame")
    if frame.shape != (4,):
        raise _fail(source, "key 'artoolkit.frame' must hold 4 numbers", "artoolkit.frame")
    version = art["version"]
    if isinstance(version, bool) or not isinstance(version, int):
        raise _fail(
            source,
            f"key 'artoolkit.version' must be an integer 1..5, got {brief(version)}",
            "artoolkit.version",
            version,
        )
    model = DistortionModel.from_version(version)
    return model, tuple(fac.tolist()), tuple(frame.tolist())


def from_dict(d: Any, *, source: str = "<dict>") -> CameraParams:
    """Build from the YAML/JSON form (see :func:`to_dict`); FormatError names the key."""
    if not isinstance(source, str):
        raise ConfigError(f"source must be a str, got {type(source).__name__}", key="source")
    if not isinstance(d, Mapping):
        raise _fail(source, f"expected a mapping at the top level, got {type(d).__name__}")
    d = _normalise_opencv_storage(d)
    allowed = {"width", "height", "K", "dist", "artoolkit"}
    unknown = sorted(set(map(str, d)) - allowed)
    if unknown:
        raise _fail(
            source, f"unknown key(s) {brief(unknown)} (allowed: {sorted(allowed)!r})", unknown[0]
        )
    for key in ("width", "height", "K"):
        if key not in d:
            raise _fail(source, f"missing key {key!r}", key)
    w, h = d["width"], d["height"]
    for key, v in (("width", w), ("height", h)):
        if isinstance(v, bool) or not isinstance(v, int):
            raise _fail(source, f"key {key!r} must be an integer, got {brief(v)}", key, v)
    K = _numeric_array(d["K"], source, "K")
    if K.size == 9:
        K = K.reshape(3, 3)
    if K.shape != (3, 3):
        raise _fail(source, f"key 'K' must be 3x3, got shape {K.shape!r}", "K")
    dist = _numeric_array(d.get("dist", [0.0] * 5), source, "dist").reshape(-1)
    if len(dist) == 4:
        dist = np.append(dist, 0.0)
    if len(dist) == 8 and np.all(dist[5:] == 0.0):
        dist = dist[:5]
    if len(dist) != 5:
        raise _fail(
            source, f"key 'dist' must be [k1, k2, p1, p2, k3], got {len(dist)} values", "dist"
        )
    try:
        if "artoolkit" in d:
            model, fac, frame = _artoolkit_model(d["artoolkit"], source)
            return CameraParams(w, h, K, dist, model, fac, frame, source)  # type: ignore[arg-type]
        return CameraParams(w, h, K, dist, source=source)
    except ConfigError as exc:
        message = str(exc) if source in str(exc) else f"{source!r}: {exc}"
        raise FormatError(message, path=source, key=exc.key, value=exc.value) from None


def _load_yaml(text: str, source: str) -> Any:
    """Camera YAML through the package's one reader, with OpenCV's ``!!opencv-matrix`` tag."""

    def opencv_matrix(m: dict[str, Any]) -> Any:
        try:
            return np.reshape(
                np.array(m["data"], dtype=np.float64), (int(m["rows"]), int(m["cols"]))
            )
        except (KeyError, TypeError, ValueError, OverflowError):
            raise _fail(source, f"malformed !!opencv-matrix {brief(m)}") from None

    if text.startswith("%YAML:"):  # cv2.FileStorage's header, which PyYAML does not accept
        text = "\n" + text.split("\n", 1)[1] if "\n" in text else ""
    return parse_yaml(
        text,
        source,
        what="camera file",
        constructors={"tag:yaml.org,2002:opencv-matrix": opencv_matrix},
    )


def _from_text(data: bytes, source: str, suffix: str) -> CameraParams:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _fail(source, f"not UTF-8 text: {exc}") from None
    if suffix == ".json":
        obj = parse_json(text, source, what="camera file")
    else:
        obj = _load_yaml(text, source)
    return from_dict(obj, source=source)


def save(cam: CameraParams, path: str | os.PathLike[str], *, version: int | None = None) -> Path:
    """Write ``cam`` atomically as ``.dat``, ``.yaml`` / ``.yml`` or ``.json`` (by suffix)."""
    p = as_path(path, what="camera file", key="path")
    suffix = p.suffix.lower()
    if suffix in _TEXT_SUFFIXES:
        if version is not None:
            raise ConfigError(
                f"version={brief(version)} applies to .dat files, not {str(p)!r}", key="version"
            )
        if suffix == ".json":
            return write_json_atomic(p, to_dict(cam))
        import yaml

        return write_text_atomic(p, yaml.safe_dump(to_dict(cam), sort_keys=False))
    return write_bytes_atomic(p, to_dat_bytes(cam, version))
