"""Reference cube-map addressing and sampling on the CPU (numpy).

Written from the face-selection table of the OpenGL ES 2.0 specification §3.7.5 (Table 3.21),
not from the library's renderer: a direction's major axis picks the face, and

=====  =====  =====  ====
face    sc     tc     ma
=====  =====  =====  ====
+X     -rz    -ry    rx
-X     +rz    -ry    rx
+Y     +rx    +rz    ry
-Y     +rx    -rz    ry
+Z     +rx    -ry    rz
-Z     -rx    -ry    rz
=====  =====  =====  ====

``s = (sc / |ma| + 1) / 2``, ``t = (tc / |ma| + 1) / 2``. A cube map here is an array
``(6, S, S, C)`` in face order +X, -X, +Y, -Y, +Z, -Z whose row ``j`` holds t in
``[j / S, (j + 1) / S)`` (row 0 is the first row uploaded, i.e. glReadPixels' row 0) and column
``i`` holds s likewise. Sampling is bilinear with CLAMP_TO_EDGE inside each face (ES 2.0 has no
seamless cube filtering).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "FACE_NAMES",
    "direction_to_face",
    "face_directions",
    "sample_cube",
]

FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")


def face_directions(size: int) -> np.ndarray:
    """Unnormalised directions through the centres of every texel.

    Returns
    -------
    (6, size, size, 3) float64
        ``out[f, j, i]`` is the direction whose lookup lands on texel column i, row j of face f.
    """
    c = (np.arange(size, dtype=np.float64) + 0.5) / size * 2.0 - 1.0
    sc, tc = np.meshgrid(c, c)  # sc along columns (i), tc along rows (j)
    one = np.ones_like(sc)
    faces = [
        np.stack([one, -tc, -sc], axis=-1),  # +X: sc=-rz, tc=-ry
        np.stack([-one, -tc, sc], axis=-1),  # -X: sc=+rz, tc=-ry
        np.stack([sc, one, tc], axis=-1),  # +Y: sc=+rx, tc=+rz
        np.stack([sc, -one, -tc], axis=-1),  # -Y: sc=+rx, tc=-rz
        np.stack([sc, -tc, one], axis=-1),  # +Z: sc=+rx, tc=-ry
        np.stack([-sc, -tc, -one], axis=-1),  # -Z: sc=-rx, tc=-ry
    ]
    return np.stack(faces, axis=0)


def direction_to_face(d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face index and (s, t) in [0, 1] of directions ``d`` (..., 3) (Table 3.21).

    Ties between axes go to x, then y, then z. Zero vectors map to face +X at its centre.
    """
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    use_x = (ax >= ay) & (ax >= az)
    use_y = ~use_x & (ay >= az)
    use_z = ~use_x & ~use_y
    face = np.where(
        use_x, np.where(x >= 0, 0, 1), np.where(use_y, np.where(y >= 0, 2, 3), 0)
    ).astype(np.int64)
    face = np.where(use_z, np.where(z >= 0, 4, 5), face)
    sc = np.select(
        [face == 0, face == 1, face == 2, face == 3, face == 4], [-z, z, x, x, x], default=-x
    )
    tc = np.select(
        [face == 0, face == 1, face == 2, face == 3, face == 4], [-y, -y, z, -z, -y], default=-y
    )
    ma = np.select([use_x, use_y], [ax, ay], default=az)
    safe = np.where(ma > 0, ma, 1.0)
    s = np.where(ma > 0, 0.5 * (sc / safe + 1.0), 0.5)
    t = np.where(ma > 0, 0.5 * (tc / safe + 1.0), 0.5)
    return face, s, t


def sample_cube(cube: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Bilinear cube-map lookup of directions ``d`` (..., 3) with per-face CLAMP_TO_EDGE.

    Parameters
    ----------
    cube : (6, S, S, C) float or uint8
    d : (..., 3) float64

    Returns
    -------
    (..., C) float64
    """
    size = cube.shape[1]
    face, s, t = direction_to_face(d)
    x = s * size - 0.5
    y = t * size - 0.5
    x0 = np.floor(x)
    y0 = np.floor(y)
    fx = (x - x0)[..., None]
    fy = (y - y0)[..., None]
    i0 = np.clip(x0, 0, size - 1).astype(np.int64)
    i1 = np.clip(x0 + 1, 0, size - 1).astype(np.int64)
    j0 = np.clip(y0, 0, size - 1).astype(np.int64)
    j1 = np.clip(y0 + 1, 0, size - 1).astype(np.int64)
    c = cube.astype(np.float64)
    top = c[face, j0, i0] * (1 - fx) + c[face, j0, i1] * fx
    bot = c[face, j1, i0] * (1 - fx) + c[face, j1, i1] * fx
    return np.asarray(top * (1 - fy) + bot * fy, dtype=np.float64)
