"""Port of ARToolKit 2.72's ``arGetTransMat`` / ``arGetTransMatCont`` (the ``artoolkit``
estimator of :mod:`andar_py.tracking.pose`): lib/SRC/AR/arGetTransMat.c, arGetTransMat2.c,
arGetTransMat3.c. Conventions as in :mod:`andar_py.tracking.pose` (ideal pixels in, marker →
camera ``(R, t)`` out)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import TrackingError
from ._posemath import _translation_lsq

# ARToolKit constants (config.h / arGetTransMat.c)
AR_GET_TRANS_MAT_MAX_LOOP_COUNT = 5
AR_GET_TRANS_MAT_MAX_FIT_ERROR = 1.0  # px², mean squared reprojection error
AR_GET_TRANS_CONT_MAT_MAX_FIT_ERROR = 1.0  # px²
MODIFY_MATRIX_STEP_DEG = 10.0  # arModifyMatrix's initial step, degrees
MODIFY_MATRIX_ITERATIONS = 10


def _ar_get_rot(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Port of arGetRot (arGetTransMat2.c), vectorised: angles (N,) → rotations (N, 3, 3)."""
    sa, ca, sb, cb, sc, cc = np.sin(a), np.cos(a), np.sin(b), np.cos(b), np.sin(c), np.cos(c)
    A, B, C = sa * ca, sa * sa, ca * ca
    D, E, F, G = ca * sb, cb * sc, cb * cc, sa * sb
    R = np.empty((*np.shape(a), 3, 3))
    R[..., 0, 0] = C * F + B * cc + A * (E - sc)
    R[..., 0, 1] = -C * E - B * sc + A * (F - cc)
    R[..., 0, 2] = D
    R[..., 1, 0] = A * (F - cc) + B * E + C * sc
    R[..., 1, 1] = A * (-E + sc) + B * F + C * cc
    R[..., 1, 2] = G
    R[..., 2, 0] = -D * cc - G * sc
    R[..., 2, 1] = D * sc - G * cc
    R[..., 2, 2] = cb
    return R


def _clamp_pair(cosv: float, sinv: float) -> tuple[float, float]:
    # arGetAngle's clamps: an out-of-range cosine or sine snaps the pair to an axis.
    if cosv > 1.0:
        cosv, sinv = 1.0, 0.0
    if cosv < -1.0:
        cosv, sinv = -1.0, 0.0
    if sinv > 1.0:
        sinv, cosv = 1.0, 0.0
    if sinv < -1.0:
        sinv, cosv = -1.0, 0.0
    return cosv, sinv


def _ar_get_angle(R: np.ndarray) -> tuple[float, float, float]:
    """Port of arGetAngle (arGetTransMat2.c): rotation → the (a, b, c) arGetRot angles.

    ARToolKit only treats ``b ≈ 0`` as degenerate; ``b ≈ π`` (a marker facing the camera
    squarely, R[2][2] = -1) divides by ~0 there. Both ends use the degenerate branch here.
    """
    cosb = min(1.0, max(-1.0, float(R[2, 2])))
    b = math.acos(cosb)
    r02, r12 = float(R[0, 2]), float(R[1, 2])
    n2 = r02 * r02 + r12 * r12
    sinb = math.sin(b)
    if abs(sinb) >= 1e-6 and n2 > 1e-12:
        cosa, sina = _clamp_pair(r02 / sinb, r12 / sinb)
        a = math.acos(cosa)
        if sina < 0:
            a = -a
        sinc = (float(R[2, 1]) * r02 - float(R[2, 0]) * r12) / n2
        cosc = -(r02 * float(R[2, 0]) + r12 * float(R[2, 1])) / n2
        cosc, sinc = _clamp_pair(cosc, sinc)
        c = math.acos(cosc)
        if sinc < 0:
            c = -c
        return a, b, c
    a = 0.0
    if cosb > 0.0:  # b = 0: arGetRot(0, 0, c) = Rz(c)
        b = 0.0
        cosc, sinc = float(R[0, 0]), float(R[1, 0])
    else:  # b = π: arGetRot(0, π, c) has R[1][0] = sin c, R[1][1] = cos c
        b = math.pi
        cosc, sinc = float(R[1, 1]), float(R[1, 0])
    cosc, sinc = _clamp_pair(cosc, sinc)
    c = math.acos(cosc)
    if sinc < 0:
        c = -c
    return a, b, c


_NEIGHBOURS = np.array(
    [(t1, t2, t3) for t1 in (-1, 0, 1) for t2 in (-1, 0, 1) for t3 in (-1, 0, 1)], dtype=np.float64
)


def _ar_modify_matrix(
    K: np.ndarray, R: np.ndarray, t: np.ndarray, X: np.ndarray, u: np.ndarray
) -> tuple[np.ndarray, float]:
    """Port of arModifyMatrix (arGetTransMat2.c): refine R by coordinate descent on the
    arGetRot angles with t fixed; returns (R, mean squared reprojection error in px²)."""
    a, b, c = _ar_get_angle(R)
    angles = np.array([a, b, c])
    factor = math.radians(MODIFY_MATRIX_STEP_DEG)
    best = angles
    minerr = math.inf
    for _ in range(MODIFY_MATRIX_ITERATIONS):
        cand = angles + factor * _NEIGHBOURS  # (27, 3), t3 fastest as in the C loops
        Rs = _ar_get_rot(cand[:, 0], cand[:, 1], cand[:, 2])
        P = np.einsum("nij,pj->npi", Rs, X) + t  # (27, 4, 3)
        z = P[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            x, y = P[..., 0] / z, P[..., 1] / z
            px = K[0, 0] * x + K[0, 1] * y + K[0, 2]
            py = K[1, 1] * y + K[1, 2]
            err = np.sum((u[:, 0] - px) ** 2 + (u[:, 1] - py) ** 2, axis=1)
        err = np.where(np.all(z > 0.0, axis=1) & np.isfinite(err), err, np.inf)
        k = int(np.argmin(err))  # first minimum, like the C loop's strict "<"
        minerr = float(err[k])
        best = cand[k]
        if k == 13:  # the centre (0, 0, 0) won: halve the step
            factor *= 0.5
        angles = best
    if not math.isfinite(minerr):
        raise TrackingError("arModifyMatrix found no pose with the marker in front of the camera")
    return _ar_get_rot(best[0:1], best[1:2], best[2:3])[0], minerr / len(X)


def _ar_get_trans_mat_sub(
    K: np.ndarray, R: np.ndarray, X: np.ndarray, u: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float]:
    """Port of arGetTransMat3 + arGetTransMatSub: (translation, arModifyMatrix) twice.

    arGetTransMat3 first moves the model points to their bounding-box centre; the square's
    corners are already centred there, so that offset is zero.
    """
    t = _translation_lsq(K, R, X, u)
    R, _ = _ar_modify_matrix(K, R, t, X, u)
    t = _translation_lsq(K, R, X, u)
    R, err = _ar_modify_matrix(K, R, t, X, u)
    return R, t, err


def _ar_init_rot(K: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Port of arGetInitRot (arGetTransMat3.c) with its check_dir / check_rotation.

    ARToolKit fits each edge line to the contour pixels (arGetLine); from corners alone each
    line runs through two neighbouring corners. Opposite edges meet at a vanishing point whose
    back-projected ray ``K⁻¹ v`` is the direction of the marker axis parallel to them.
    """
    ph = np.concatenate([u, np.ones((4, 1))], axis=1)
    lines = np.cross(ph, np.roll(ph, -1, axis=0))  # line i runs from corner i to corner i+1
    Kinv = np.linalg.inv(K)
    axes = []
    # j = 0: top/bottom edges (marker x, from TL to TR); j = 1: right/left (marker y, BL → TL)
    for j, (st, ed) in enumerate(((0, 1), (3, 0))):
        v = np.cross(lines[j], lines[j + 2])
        d = Kinv @ v
        n = float(np.linalg.norm(d))
        if not n > 0.0 or not math.isfinite(n):
            raise TrackingError("opposite marker edges coincide (degenerate corners)")
        d = d / n
        # check_dir: move along d from a point on the ray through `st` and compare the image
        # direction with st → ed; flip d if they disagree.
        w0 = Kinv @ np.array([u[st, 0], u[st, 1], 1.0]) * 10.0
        w1 = w0 + d
        h0, h1 = (K[2] @ w0), (K[2] @ w1)
        if h0 == 0.0 or h1 == 0.0:
            raise TrackingError("check_dir: vanishing direction projects to infinity")
        c0 = (K @ w0)[:2] / h0
        c1 = (K @ w1)[:2] / h1
        if float(np.dot(u[ed] - u[st], c1 - c0)) < 0.0:
            d = -d
        axes.append(d)
    v1, v2 = axes
    # check_rotation: make the two axes orthogonal by turning each by (90° - angle)/2 within
    # their plane (ARToolKit solves the same condition as a pair of quadratics).
    s, dlt = v1 + v2, v1 - v2
    ns, nd = float(np.linalg.norm(s)), float(np.linalg.norm(dlt))
    if not (ns > 1e-9 and nd > 1e-9):
        raise TrackingError("check_rotation: the marker's edge directions are parallel")
    s, dlt = s / ns, dlt / nd
    x_axis = (s + dlt) / math.sqrt(2.0)
    y_axis = (s - dlt) / math.sqrt(2.0)
    z_axis = np.cross(x_axis, y_axis)
    return np.stack([x_axis, y_axis, z_axis / np.linalg.norm(z_axis)], axis=1)


def _ar_loop(
    K: np.ndarray, R: np.ndarray, X: np.ndarray, u: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float]:
    """arGetTransMat's outer loop: arGetTransMat3 until err < AR_GET_TRANS_MAT_MAX_FIT_ERROR."""
    t = np.zeros(3)
    err = math.inf
    for _ in range(AR_GET_TRANS_MAT_MAX_LOOP_COUNT):
        R, t, err = _ar_get_trans_mat_sub(K, R, X, u)
        if err < AR_GET_TRANS_MAT_MAX_FIT_ERROR:
            break
    return R, t, err


def _solve_artoolkit(
    K: np.ndarray, X: np.ndarray, u: np.ndarray, previous: tuple[np.ndarray, np.ndarray] | None
) -> list[tuple[np.ndarray, np.ndarray]]:
    if previous is None:
        R, t, _ = _ar_loop(K, _ar_init_rot(K, u), X, u)  # arGetTransMat
        return [(R, t)]
    # arGetTransMatCont: start from the previous rotation; if the fit is poor, also solve
    # from scratch and keep whichever fits better.
    # A previous pose that cannot be fitted at all (e.g. it shows the marker's back) counts as
    # an infinitely bad continuous fit.
    try:
        R, t, err = _ar_loop(K, previous[0], X, u)
    except TrackingError:
        R, t, err = previous[0], previous[1], math.inf
    if err > AR_GET_TRANS_CONT_MAT_MAX_FIT_ERROR:
        try:
            R2, t2, err2 = _ar_loop(K, _ar_init_rot(K, u), X, u)
        except TrackingError:
            if not math.isfinite(err):
                raise
            err2 = math.inf
        if err2 < err:
            R, t = R2, t2
    return [(R, t)]
