"""Argument checks shared by the camera package and :mod:`andar_py.geometry`.

Every check raises a :class:`~andar_py.errors.ConfigError` that names the argument and quotes
the offending value with :func:`andar_py._io.brief` (never a numpy ``repr``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import limits
from .._io import brief
from ..errors import AndarError, ConfigError
from .constants import MAX_IMAGE_SIDE_PX

__all__ = ["as_image_points", "as_points", "check_size", "float_array"]


def _key(name: str) -> str:
    """The argument's own name in ``"function: argument"`` (the error's ``key``)."""
    return name.rsplit(": ", 1)[-1]


def float_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a float64 array (not copied when it is one).

    Raises
    ------
    ConfigError
        Naming ``name`` when ``value`` holds no numbers (strings, ragged nesting, None inside).
    """
    if isinstance(value, (str, bytes)):
        raise ConfigError(
            f"{name} must hold numbers, got {brief(value)}", key=_key(name), value=value
        )
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(
            f"{name} must hold numbers, got {brief(value)}", key=_key(name), value=value
        ) from None


def as_points(pts: Any, name: str, dim: int = 2) -> np.ndarray:
    """``pts`` as an (N, dim) float64 array of finite values; a single (dim,) point is (1, dim)."""
    arr = float_array(pts, name)
    if arr.ndim == 1 and arr.shape[0] == dim:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != dim:
        raise ConfigError(
            f"{name} must have shape (N, {dim}), got {np.shape(arr)!r}", key=_key(name), value=pts
        )
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)][:4]
        raise ConfigError(
            f"{name} contains non-finite values: {brief(bad)}", key=_key(name), value=bad
        )
    return arr


def as_image_points(pts: Any, name: str) -> np.ndarray:
    """``pts`` as (N, 2) float64 pixels inside the representable range of the lens models.

    Both directions of the distortion (:meth:`CameraParams.ideal_to_observed` and
    :meth:`CameraParams.observed_to_ideal`) take their points through here, so a point either
    direction cannot represent is refused by both in the same words.

    Raises
    ------
    ConfigError
        Non-finite values, a wrong shape, or a coordinate beyond
        :data:`andar_py.limits.MAX_POINT_PX`.
    """
    arr = as_points(pts, name)
    if arr.size:
        far = np.flatnonzero(np.abs(arr).max(axis=1) > limits.MAX_POINT_PX)
        if far.size:
            i = int(far[0])
            raise ConfigError(
                f"{name}: point {i} = {brief(arr[i])} lies beyond +-{limits.MAX_POINT_PX:g} px "
                "(andar_py.limits.MAX_POINT_PX), where no lens model is representable",
                key=_key(name),
                value=arr[i],
            )
    return arr


def check_size(
    width: Any, height: Any, where: str, exc: type[AndarError] = ConfigError
) -> tuple[int, int]:
    """``(width, height)`` as ints in ``[2, MAX_IMAGE_SIDE_PX]``; ``exc`` naming ``where``."""
    bad = (
        isinstance(width, bool)
        or isinstance(height, bool)
        or not isinstance(width, (int, float, np.integer, np.floating))
        or not isinstance(height, (int, float, np.integer, np.floating))
    )
    if not bad:
        try:
            w, h = int(width), int(height)
        except (TypeError, ValueError, OverflowError):
            bad = True
    if bad:
        raise exc(
            f"{where}: image size must be integers, got {brief(width)} x {brief(height)}",
            key="size",
            value=(width, height),
        )
    if (
        w != width
        or h != height
        or not (2 <= w <= MAX_IMAGE_SIDE_PX and 2 <= h <= MAX_IMAGE_SIDE_PX)
    ):
        raise exc(
            f"{where}: image size must be integers in [2, {MAX_IMAGE_SIDE_PX}] "
            f"(andar_py.limits.MAX_IMAGE_SIDE_PX), got {brief(width)} x {brief(height)}",
            key="size",
            value=(width, height),
        )
    return w, h
