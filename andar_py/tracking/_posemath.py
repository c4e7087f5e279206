"""Numeric helpers shared by the pose estimators (rotations, projections, the linear
translation step). Conventions as in :mod:`andar_py.tracking.pose`."""

from __future__ import annotations

import math

import numpy as np

from ..errors import TrackingError

MAX_CONDITION = 1e12  # linear systems worse than this are treated as degenerate


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _rodrigues(w: np.ndarray) -> np.ndarray:
    theta = float(np.linalg.norm(w))
    if theta < 1e-12:
        return np.eye(3) + _skew(w)
    k = w / theta
    K = _skew(k)
    return np.eye(3) + math.sin(theta) * K + (1.0 - math.cos(theta)) * (K @ K)


def _orthonormalize(R: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(R)
    D = np.diag([1.0, 1.0, float(np.sign(np.linalg.det(U @ Vt))) or 1.0])
    return U @ D @ Vt


def rotation_angle_deg(Ra: np.ndarray, Rb: np.ndarray) -> float:
    """Angle of ``Ra^T Rb`` in degrees (the geodesic distance between two rotations)."""
    Rr = Ra.T @ Rb
    # atan2(sin, cos) keeps small angles accurate, where acos of the trace loses half the digits.
    sin = 0.5 * math.sqrt(
        (Rr[2, 1] - Rr[1, 2]) ** 2 + (Rr[0, 2] - Rr[2, 0]) ** 2 + (Rr[1, 0] - Rr[0, 1]) ** 2
    )
    cos = (float(np.trace(Rr)) - 1.0) / 2.0
    return math.degrees(math.atan2(sin, cos))


def _project_ideal(K: np.ndarray, R: np.ndarray, t: np.ndarray, X: np.ndarray) -> np.ndarray:
    P = X @ R.T + t
    z = P[:, 2]
    if not np.all(z > 0.0):
        raise TrackingError("pose puts marker corners behind the camera")
    x, y = P[:, 0] / z, P[:, 1] / z
    return np.stack([K[0, 0] * x + K[0, 1] * y + K[0, 2], K[1, 1] * y + K[1, 2]], axis=1)


def _rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def _ideal_error(
    K: np.ndarray, R: np.ndarray, t: np.ndarray, X: np.ndarray, u: np.ndarray
) -> float:
    try:
        return _rms(_project_ideal(K, R, t, X), u)
    except TrackingError:
        return math.inf


def _translation_lsq(K: np.ndarray, R: np.ndarray, X: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Least-squares translation for a fixed rotation (the linear step of arGetTransMatSub).

    Each point gives two equations linear in t, from ``u·(w_z + t_z) = (K (w + t))_x``.
    """
    W = X @ R.T
    fx, s, cx = K[0]
    fy, cy = K[1, 1], K[1, 2]
    n = len(X)
    A = np.zeros((2 * n, 3))
    b = np.zeros(2 * n)
    A[0::2, 0] = fx
    A[0::2, 1] = s
    A[0::2, 2] = cx - u[:, 0]
    b[0::2] = u[:, 0] * W[:, 2] - fx * W[:, 0] - s * W[:, 1] - cx * W[:, 2]
    A[1::2, 1] = fy
    A[1::2, 2] = cy - u[:, 1]
    b[1::2] = u[:, 1] * W[:, 2] - fy * W[:, 1] - cy * W[:, 2]
    AtA = A.T @ A
    ev = np.linalg.eigvalsh(AtA)  # ascending; AtA's condition is A's squared
    if not ev[0] > ev[-1] / MAX_CONDITION**2:
        raise TrackingError("translation is undetermined (degenerate corner geometry)")
    return np.linalg.solve(AtA, A.T @ b)
